// Chart layout and drawing. Text uses the embedded font at scale 2 (18 px line height).
#include "chart_renderer.hpp"

#include <algorithm>
#include <cmath>

#include "line_raster.hpp"

namespace walk::plot {
namespace {

constexpr int kFontScale = 2;
constexpr int kTickLen = 5;
constexpr int kTickGap = 4;        // tick mark to tick label
constexpr int kOuterPad = 12;      // panel edge to the outermost text
constexpr int kLabelGap = 8;       // tick labels to axis label
constexpr double kRangeMargin = 0.04;  // fraction of the data span added on each side
constexpr double kPixelLimit = 1e7;    // pixel coordinates are clamped to +-this

constexpr Rgb kTextColor{38, 38, 38};
constexpr Rgb kTitleColor{20, 20, 20};
constexpr Rgb kFrameColor{64, 64, 64};
constexpr Rgb kGridColor{228, 228, 228};
constexpr Rgb kLegendBorder{190, 190, 190};
constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kMutedText{150, 150, 150};

int lineHeight() { return textHeight(kFontScale); }

bool hasLegend(const Chart& chart) {
  if (!chart.legend) return false;
  return std::any_of(chart.series.begin(), chart.series.end(),
                     [](const Series& s) { return !s.label.empty(); });
}

Rgb seriesColor(const Chart& chart, std::size_t i) {
  return chart.series[i].color.value_or(paletteColor(i));
}

// Ticks for a pixel length: about one per `px_per_tick`, coarsened until labels fit.
AxisLayout makeAxis(double lo, double hi, int length_px, int px_per_tick, bool horizontal) {
  AxisLayout axis;
  axis.lo = lo;
  axis.hi = hi;
  axis.ticks = niceTicks(lo, hi, std::max(2, length_px / px_per_tick));
  for (int attempt = 0; attempt < 12; ++attempt) {
    axis.labels = formatTicks(axis.ticks.values, axis.ticks.step);
    const double spacing_px = axis.ticks.step / (hi - lo) * length_px;
    int need = lineHeight() + 6;
    if (horizontal) {
      need = 0;
      for (const auto& l : axis.labels) need = std::max(need, textWidth(l, kFontScale));
      need += 16;
    }
    if (spacing_px >= need || axis.ticks.values.size() <= 2) break;
    axis.ticks = coarserTicks(lo, hi, axis.ticks.step);
  }
  return axis;
}

int maxLabelWidth(const std::vector<std::string>& labels) {
  int w = 0;
  for (const auto& l : labels) w = std::max(w, textWidth(l, kFontScale));
  return w;
}

double clampPixel(double v) { return std::clamp(v, -kPixelLimit, kPixelLimit); }

struct Mapper {
  const ChartLayout& L;
  double px(double x) const {
    if (!std::isfinite(x)) return x;
    return clampPixel(L.plot.x0 + (x - L.x.lo) / (L.x.hi - L.x.lo) * L.plot.w);
  }
  double py(double y) const {
    if (!std::isfinite(y)) return y;
    return clampPixel(L.plot.y1() - (y - L.y.lo) / (L.y.hi - L.y.lo) * L.plot.h);
  }
};

void drawGridAndTicks(Canvas& canvas, const ChartLayout& L, const Mapper& m) {
  const PixelRect& p = L.plot;
  for (std::size_t i = 0; i < L.x.ticks.values.size(); ++i) {
    const int col = std::clamp(static_cast<int>(std::floor(m.px(L.x.ticks.values[i]))), p.x0,
                               p.x1() - 1);
    canvas.fillRect({col, p.y0, 1, p.h}, kGridColor);
    canvas.fillRect({col, p.y1(), 1, kTickLen + 1}, kFrameColor);
    canvas.drawText(L.x.labels[i], col + 1, p.y1() + 1 + kTickLen + kTickGap, kFontScale,
                    kTextColor, TextAnchor::center);
  }
  for (std::size_t i = 0; i < L.y.ticks.values.size(); ++i) {
    const int row = std::clamp(static_cast<int>(std::floor(m.py(L.y.ticks.values[i]))), p.y0,
                               p.y1() - 1);
    canvas.fillRect({p.x0, row, p.w, 1}, kGridColor);
    canvas.fillRect({p.x0 - 1 - kTickLen, row, kTickLen + 1, 1}, kFrameColor);
    // Vertically centred on the tick: the cap height is 7 rows of the 9-row cell.
    canvas.drawText(L.y.labels[i], p.x0 - 1 - kTickLen - kTickGap,
                    row - (kGlyphAscent * kFontScale) / 2, kFontScale, kTextColor,
                    TextAnchor::right);
  }
}

void drawSeries(Canvas& canvas, const Chart& chart, const Mapper& m, CoverageMask& mask,
                std::vector<std::uint8_t>& occupied) {
  std::vector<double> px, py;
  for (std::size_t si = 0; si < chart.series.size(); ++si) {
    const Series& s = chart.series[si];
    px.resize(s.x.size());
    py.resize(s.y.size());
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      px[i] = m.px(s.x[i]);
      py[i] = m.py(s.y[i]);
    }
    if (s.style != Style::points) rasterizePolyline(mask, px, py, s.line_width_px, s.dash);
    if (s.style != Style::line)
      for (std::size_t i = 0; i < px.size(); ++i)
        if (std::isfinite(px[i]) && std::isfinite(py[i]))
          rasterizeDisc(mask, px[i], py[i], s.marker_radius_px);
    mask.compositeAndClear(canvas, seriesColor(chart, si), &occupied);
  }
}

void drawLegend(Canvas& canvas, const Chart& chart, const ChartLayout& L,
                const std::vector<std::uint8_t>& occupied) {
  constexpr int kPad = 8, kSwatch = 30, kSwatchGap = 8, kRowGap = 4, kInset = 10;
  std::vector<std::size_t> entries;
  int text_w = 0;
  for (std::size_t i = 0; i < chart.series.size(); ++i)
    if (!chart.series[i].label.empty()) {
      entries.push_back(i);
      text_w = std::max(text_w, textWidth(chart.series[i].label, kFontScale));
    }
  const int row_h = lineHeight() + kRowGap;
  const PixelRect& p = L.plot;
  // Only as many rows as fit inside the plot area.
  const int max_rows = std::max(0, (p.h - 2 * kInset - 2 * kPad + kRowGap) / row_h);
  if (static_cast<int>(entries.size()) > max_rows) entries.resize(max_rows);
  if (entries.empty()) return;
  const int box_w = kPad + kSwatch + kSwatchGap + text_w + kPad;
  const int box_h = kPad + static_cast<int>(entries.size()) * row_h - kRowGap + kPad;

  // Corner covering the fewest drawn data pixels; ties keep the order below.
  const int left = p.x0 + kInset, right = p.x1() - kInset - box_w;
  const int top = p.y0 + kInset, bottom = p.y1() - kInset - box_h;
  const PixelRect candidates[4] = {{right, top, box_w, box_h}, {left, top, box_w, box_h},
                                   {right, bottom, box_w, box_h}, {left, bottom, box_w, box_h}};
  PixelRect box = candidates[0];
  long best = -1;
  for (const PixelRect& c : candidates) {
    long count = 0;
    for (int y = std::max(c.y0, p.y0); y < std::min(c.y1(), p.y1()); ++y)
      for (int x = std::max(c.x0, p.x0); x < std::min(c.x1(), p.x1()); ++x)
        count += occupied[static_cast<std::size_t>(y - p.y0) * p.w + (x - p.x0)];
    if (best < 0 || count < best) {
      best = count;
      box = c;
    }
  }

  canvas.fillRect(box, kWhite, 0.9f);
  canvas.strokeRect(box, kLegendBorder);
  CoverageMask mask(PixelRect{box.x0, box.y0, box.w, box.h});
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const Series& s = chart.series[entries[k]];
    const int row_top = box.y0 + kPad + static_cast<int>(k) * row_h;
    const double yc = row_top + (kGlyphAscent * kFontScale) / 2.0;
    const double x0 = box.x0 + kPad, x1 = x0 + kSwatch;
    if (s.style != Style::points) {
      const double xs[2] = {x0 + 1.0, x1 - 1.0}, ys[2] = {yc, yc};
      rasterizePolyline(mask, xs, ys, s.line_width_px, s.dash);
    }
    if (s.style != Style::line) rasterizeDisc(mask, 0.5 * (x0 + x1), yc, s.marker_radius_px);
    mask.compositeAndClear(canvas, seriesColor(chart, entries[k]));
    canvas.drawText(s.label, static_cast<int>(x1) + kSwatchGap, row_top, kFontScale, kTextColor);
  }
}

// Text that fits in max_w pixels: at kFontScale, else at scale 1, else cut with "..".
struct FittedText {
  std::string text;
  int scale = kFontScale;
};

FittedText fitText(const std::string& text, int max_w) {
  if (textWidth(text, kFontScale) <= max_w) return {text, kFontScale};
  if (textWidth(text, 1) <= max_w) return {text, 1};
  std::string cut = text;
  while (!cut.empty() && textWidth(cut + "..", 1) > max_w) cut.pop_back();
  return {cut + "..", 1};
}

bool hasDrawableData(const Chart& chart) {
  for (const Series& s : chart.series)
    for (std::size_t i = 0; i < s.x.size(); ++i)
      if (std::isfinite(s.x[i]) && std::isfinite(s.y[i])) return true;
  return false;
}

}  // namespace

void autoRange(const Chart& chart, bool x_axis, double& lo, double& hi) {
  const std::optional<AxisRange>& fixed = x_axis ? chart.x_range : chart.y_range;
  if (fixed) {
    lo = fixed->min;
    hi = fixed->max;
    return;
  }
  lo = INFINITY;
  hi = -INFINITY;
  for (const Series& s : chart.series)
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      if (!std::isfinite(s.x[i]) || !std::isfinite(s.y[i])) continue;
      const double v = x_axis ? s.x[i] : s.y[i];
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  if (lo > hi) {  // no finite data
    lo = 0.0;
    hi = 1.0;
    return;
  }
  // Keeps the span and margins finite for data near the double range (+-1.8e308).
  constexpr double kMaxMagnitude = 1e300;
  lo = std::clamp(lo, -kMaxMagnitude, kMaxMagnitude);
  hi = std::clamp(hi, -kMaxMagnitude, kMaxMagnitude);
  const double span = hi - lo;
  const double scale = std::max(std::abs(lo), std::abs(hi));
  if (span <= 1e-12 * scale || span == 0.0) {  // constant: widen around the value
    const double pad = scale > 0.0 ? 0.1 * scale : 1.0;
    lo -= pad;
    hi += pad;
    return;
  }
  lo -= kRangeMargin * span;
  hi += kRangeMargin * span;
}

ChartLayout layoutChart(const Chart& chart, PixelRect area, int min_left_margin) {
  ChartLayout L;
  L.area = area;
  double xlo, xhi, ylo, yhi;
  autoRange(chart, true, xlo, xhi);
  autoRange(chart, false, ylo, yhi);

  const int h = lineHeight();
  const int top = kOuterPad + (chart.title.empty() ? 4 : h + 10);
  const int bottom = 1 + kTickLen + kTickGap + h + (chart.x_label.empty() ? 0 : kLabelGap + h) +
                     kOuterPad;
  const int plot_h = std::max(10, area.h - top - bottom);
  L.y = makeAxis(ylo, yhi, plot_h, 55, false);

  const int y_label_w = chart.y_label.empty() ? 0 : h + kLabelGap;
  L.left_margin = std::max(min_left_margin, kOuterPad + y_label_w + maxLabelWidth(L.y.labels) +
                                                kTickGap + kTickLen + 1);
  // Right margin: room for half of the last x tick label.
  int right = 24;
  int plot_w = std::max(10, area.w - L.left_margin - right);
  for (int pass = 0; pass < 2; ++pass) {
    L.x = makeAxis(xlo, xhi, plot_w, 110, true);
    if (!L.x.labels.empty()) {
      const double last_px = (L.x.ticks.values.back() - xlo) / (xhi - xlo) * plot_w;
      const int overhang = static_cast<int>(std::ceil(
          last_px + textWidth(L.x.labels.back(), kFontScale) / 2.0 + kOuterPad - plot_w));
      right = std::max(right, overhang);
    }
    plot_w = std::max(10, area.w - L.left_margin - right);
  }
  L.plot = {area.x0 + L.left_margin, area.y0 + top, plot_w, plot_h};
  return L;
}

void renderChart(Canvas& canvas, const Chart& chart, const ChartLayout& L) {
  const Mapper m{L};
  const PixelRect& p = L.plot;
  drawGridAndTicks(canvas, L, m);

  CoverageMask mask(p);
  std::vector<std::uint8_t> occupied(static_cast<std::size_t>(p.w) * p.h, 0);
  drawSeries(canvas, chart, m, mask, occupied);
  if (!hasDrawableData(chart))
    canvas.drawText("no data", p.x0 + p.w / 2, p.y0 + p.h / 2 - lineHeight() / 2, kFontScale,
                    kMutedText, TextAnchor::center);

  canvas.strokeRect({p.x0 - 1, p.y0 - 1, p.w + 2, p.h + 2}, kFrameColor);
  if (hasLegend(chart)) drawLegend(canvas, chart, L, occupied);

  const int h = lineHeight();
  if (!chart.title.empty()) {
    // Bold: the glyphs drawn twice, one pixel apart.
    const FittedText t = fitText(chart.title, L.area.w - 2 * kOuterPad - 1);
    const int half_w = textWidth(t.text, t.scale) / 2;
    const int cx = std::clamp(p.x0 + p.w / 2, L.area.x0 + half_w + kOuterPad,
                              L.area.x1() - half_w - kOuterPad - 1);
    const int ty = L.area.y0 + kOuterPad + (kFontScale - t.scale) * kGlyphAscent / 2;
    canvas.drawText(t.text, cx, ty, t.scale, kTitleColor, TextAnchor::center);
    canvas.drawText(t.text, cx + 1, ty, t.scale, kTitleColor, TextAnchor::center);
  }
  if (!chart.x_label.empty()) {
    const FittedText t = fitText(chart.x_label, p.w);
    canvas.drawText(t.text, p.x0 + p.w / 2, p.y1() + 1 + kTickLen + kTickGap + h + kLabelGap,
                    t.scale, kTextColor, TextAnchor::center);
  }
  if (!chart.y_label.empty()) {
    const FittedText t = fitText(chart.y_label, p.h);
    canvas.drawTextVertical(t.text, L.area.x0 + kOuterPad + h / 2, p.y0 + p.h / 2, t.scale,
                            kTextColor);
  }
}

}  // namespace walk::plot
