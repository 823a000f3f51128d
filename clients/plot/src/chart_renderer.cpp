// Chart layout and drawing with cairo: anti-aliased paths, dashes, clipping and the toy text API
// (fontconfig's sans-serif face).
#include "chart_renderer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

namespace walk::plot {
namespace {

constexpr double kFontSize = 13.0;   // tick labels, axis labels, legend (pixels)
constexpr double kTitleSize = 15.0;  // bold title
constexpr double kMinFontSize = 9.0; // long titles and labels shrink down to this, then are cut
constexpr int kTickLen = 5;
constexpr int kTickGap = 4;        // tick mark to tick label
constexpr int kOuterPad = 12;      // panel edge to the outermost text
constexpr int kLabelGap = 8;       // tick labels to axis label
constexpr double kRangeMargin = 0.04;  // fraction of the data span added on each side
constexpr double kPixelLimit = 1e15;   // mapped coordinates are clamped to +-this, then clipped
constexpr double kClipSlack = 50.0;    // segments are cut to the plot area grown by this (px)

constexpr Rgb kTextColor{38, 38, 38};
constexpr Rgb kTitleColor{20, 20, 20};
constexpr Rgb kFrameColor{64, 64, 64};
constexpr Rgb kGridColor{228, 228, 228};
constexpr Rgb kLegendBorder{190, 190, 190};
constexpr Rgb kWhite{255, 255, 255};
constexpr Rgb kMutedText{150, 150, 150};

enum class Anchor { left, center, right };

void setColor(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo_set_source_rgba(cr, c.r / 255.0, c.g / 255.0, c.b / 255.0, alpha);
}

void setFont(cairo_t* cr, double size_px, bool bold = false) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL,
                         bold ? CAIRO_FONT_WEIGHT_BOLD : CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, size_px);
}

// cairo refuses invalid UTF-8 (and then draws nothing more): invalid bytes become '?'.
std::string validUtf8(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const int len = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    bool ok = len > 0 && i + len <= s.size() && !(len == 1 && b < 0x20 && b != '\t');
    for (int k = 1; ok && k < len; ++k) ok = (static_cast<unsigned char>(s[i + k]) >> 6) == 0x2;
    if (ok) {
      out.append(s, i, len);
      i += len;
    } else {
      out.push_back('?');
      ++i;
    }
  }
  return out;
}

double textWidth(cairo_t* cr, const std::string& text) {
  cairo_text_extents_t e;
  cairo_text_extents(cr, validUtf8(text).c_str(), &e);
  return e.x_advance;
}

int lineHeight(cairo_t* cr) {
  cairo_font_extents_t e;
  cairo_font_extents(cr, &e);
  return static_cast<int>(std::ceil(e.ascent + e.descent));
}

// Text with the top of its line at y; x is the anchor point.
void drawText(cairo_t* cr, const std::string& text, double x, double y, Rgb c,
              Anchor anchor = Anchor::left) {
  const std::string t = validUtf8(text);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  const double w = textWidth(cr, t);
  const double left = anchor == Anchor::left ? x : anchor == Anchor::center ? x - w / 2 : x - w;
  setColor(cr, c);
  cairo_move_to(cr, std::round(left), std::round(y + fe.ascent));
  cairo_show_text(cr, t.c_str());
}

bool hasLegend(const Chart& chart) {
  if (!chart.legend) return false;
  return std::any_of(chart.series.begin(), chart.series.end(),
                     [](const Series& s) { return !s.label.empty(); });
}

Rgb seriesColor(const Chart& chart, std::size_t i) {
  return chart.series[i].color.value_or(paletteColor(i));
}

// Ticks for a pixel length: about one per `px_per_tick`, coarsened until labels fit.
AxisLayout makeAxis(cairo_t* cr, double lo, double hi, int length_px, int px_per_tick,
                    bool horizontal) {
  AxisLayout axis;
  axis.lo = lo;
  axis.hi = hi;
  axis.ticks = niceTicks(lo, hi, std::max(2, length_px / px_per_tick));
  for (int attempt = 0; attempt < 12; ++attempt) {
    axis.labels = formatTicks(axis.ticks.values, axis.ticks.step);
    const double spacing_px = axis.ticks.step / (hi - lo) * length_px;
    double need = lineHeight(cr) + 6;
    if (horizontal) {
      need = 0;
      for (const auto& l : axis.labels) need = std::max(need, textWidth(cr, l));
      need += 16;
    }
    if (spacing_px >= need || axis.ticks.values.size() <= 2) break;
    axis.ticks = coarserTicks(lo, hi, axis.ticks.step);
  }
  return axis;
}

double maxLabelWidth(cairo_t* cr, const std::vector<std::string>& labels) {
  double w = 0;
  for (const auto& l : labels) w = std::max(w, textWidth(cr, l));
  return w;
}

struct Mapper {
  const ChartLayout& L;
  double px(double x) const {
    if (!std::isfinite(x)) return x;
    return std::clamp(L.plot.x0 + (x - L.x.lo) / (L.x.hi - L.x.lo) * L.plot.w, -kPixelLimit,
                      kPixelLimit);
  }
  double py(double y) const {
    if (!std::isfinite(y)) return y;
    return std::clamp(L.plot.y1() - (y - L.y.lo) / (L.y.hi - L.y.lo) * L.plot.h, -kPixelLimit,
                      kPixelLimit);
  }
};

// Liang-Barsky: the part [t0, t1] of segment a->b inside the rectangle; false when none.
bool clipSegment(double ax, double ay, double bx, double by, double xmin, double ymin,
                 double xmax, double ymax, double& t0, double& t1) {
  t0 = 0.0;
  t1 = 1.0;
  const double dx = bx - ax, dy = by - ay;
  const double p[4] = {-dx, dx, -dy, dy};
  const double q[4] = {ax - xmin, xmax - ax, ay - ymin, ymax - ay};
  for (int i = 0; i < 4; ++i) {
    if (p[i] == 0.0) {
      if (q[i] < 0.0) return false;
      continue;
    }
    const double r = q[i] / p[i];
    if (p[i] < 0.0) t0 = std::max(t0, r);
    else t1 = std::min(t1, r);
    if (t0 > t1) return false;
  }
  return true;
}

void setDash(cairo_t* cr, Dash dash, double w) {
  if (dash == Dash::dashed) {
    const double d[2] = {4.0 * w + 2.0, 3.0 * w + 2.0};
    cairo_set_dash(cr, d, 2, 0.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  } else if (dash == Dash::dotted) {
    const double d[2] = {0.0, 3.0 * w + 1.0};  // zero-length dashes with round caps: dots
    cairo_set_dash(cr, d, 2, 0.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  } else {
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_set_line_cap(cr, CAIRO_LINE_CAP_ROUND);
  }
}

// Polyline through the mapped points, broken at non-finite ones and cut to `clip`; an isolated
// finite point becomes a dot of the line's width.
void strokePolyline(cairo_t* cr, const std::vector<double>& px, const std::vector<double>& py,
                    const Series& s, const PixelRect& clip) {
  const double xmin = clip.x0 - kClipSlack, ymin = clip.y0 - kClipSlack;
  const double xmax = clip.x1() + kClipSlack, ymax = clip.y1() + kClipSlack;
  auto finite = [&](std::size_t i) { return std::isfinite(px[i]) && std::isfinite(py[i]); };
  std::vector<std::pair<double, double>> dots;
  bool pen = false;  // the path's current point is vertex i - 1
  for (std::size_t i = 0; i < px.size(); ++i) {
    if (!finite(i)) {
      pen = false;
      continue;
    }
    const bool prev = i > 0 && finite(i - 1), next = i + 1 < px.size() && finite(i + 1);
    if (!prev && !next) dots.emplace_back(px[i], py[i]);
    if (!prev) continue;
    double t0, t1;
    if (!clipSegment(px[i - 1], py[i - 1], px[i], py[i], xmin, ymin, xmax, ymax, t0, t1)) {
      pen = false;
      continue;
    }
    const double dx = px[i] - px[i - 1], dy = py[i] - py[i - 1];
    if (!pen || t0 > 0.0) cairo_move_to(cr, px[i - 1] + t0 * dx, py[i - 1] + t0 * dy);
    cairo_line_to(cr, px[i - 1] + t1 * dx, py[i - 1] + t1 * dy);
    pen = t1 >= 1.0;
  }
  cairo_set_line_width(cr, s.line_width_px);
  cairo_set_line_join(cr, CAIRO_LINE_JOIN_ROUND);
  setDash(cr, s.dash, s.line_width_px);
  cairo_stroke(cr);
  for (const auto& [x, y] : dots)
    if (x >= xmin && x <= xmax && y >= ymin && y <= ymax) {
      cairo_new_sub_path(cr);
      cairo_arc(cr, x, y, 0.5 * s.line_width_px, 0.0, 2.0 * std::numbers::pi);
    }
  cairo_fill(cr);
}

void fillMarkers(cairo_t* cr, const std::vector<double>& px, const std::vector<double>& py,
                 double radius_px, const PixelRect& clip) {
  for (std::size_t i = 0; i < px.size(); ++i) {
    if (!std::isfinite(px[i]) || !std::isfinite(py[i])) continue;
    if (px[i] < clip.x0 - radius_px || px[i] > clip.x1() + radius_px ||
        py[i] < clip.y0 - radius_px || py[i] > clip.y1() + radius_px)
      continue;
    cairo_new_sub_path(cr);
    cairo_arc(cr, px[i], py[i], radius_px, 0.0, 2.0 * std::numbers::pi);
  }
  cairo_fill(cr);
}

void drawGridAndTicks(cairo_t* cr, const ChartLayout& L, const Mapper& m) {
  const PixelRect& p = L.plot;
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_set_line_cap(cr, CAIRO_LINE_CAP_BUTT);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  for (std::size_t i = 0; i < L.x.ticks.values.size(); ++i) {
    const int col = std::clamp(static_cast<int>(std::floor(m.px(L.x.ticks.values[i]))), p.x0,
                               p.x1() - 1);
    setColor(cr, kGridColor);
    cairo_move_to(cr, col + 0.5, p.y0);
    cairo_line_to(cr, col + 0.5, p.y1());
    cairo_stroke(cr);
    setColor(cr, kFrameColor);
    cairo_move_to(cr, col + 0.5, p.y1());
    cairo_line_to(cr, col + 0.5, p.y1() + kTickLen + 1);
    cairo_stroke(cr);
    drawText(cr, L.x.labels[i], col + 0.5, p.y1() + 1 + kTickLen + kTickGap, kTextColor,
             Anchor::center);
  }
  for (std::size_t i = 0; i < L.y.ticks.values.size(); ++i) {
    const int row = std::clamp(static_cast<int>(std::floor(m.py(L.y.ticks.values[i]))), p.y0,
                               p.y1() - 1);
    setColor(cr, kGridColor);
    cairo_move_to(cr, p.x0, row + 0.5);
    cairo_line_to(cr, p.x1(), row + 0.5);
    cairo_stroke(cr);
    setColor(cr, kFrameColor);
    cairo_move_to(cr, p.x0 - 1 - kTickLen, row + 0.5);
    cairo_line_to(cr, p.x0, row + 0.5);
    cairo_stroke(cr);
    // Vertically centred on the tick: half the digits' height (the ascent less the descent).
    drawText(cr, L.y.labels[i], p.x0 - 1 - kTickLen - kTickGap,
             row + 0.5 - fe.ascent + 0.5 * (fe.ascent - fe.descent), kTextColor, Anchor::right);
  }
}

void drawSeries(cairo_t* cr, const Chart& chart, const Mapper& m, const PixelRect& plot) {
  cairo_save(cr);
  cairo_rectangle(cr, plot.x0, plot.y0, plot.w, plot.h);
  cairo_clip(cr);
  std::vector<double> px, py;
  for (std::size_t si = 0; si < chart.series.size(); ++si) {
    const Series& s = chart.series[si];
    px.resize(s.x.size());
    py.resize(s.y.size());
    for (std::size_t i = 0; i < s.x.size(); ++i) {
      px[i] = m.px(s.x[i]);
      py[i] = m.py(s.y[i]);
    }
    setColor(cr, seriesColor(chart, si));
    if (s.style != Style::points) strokePolyline(cr, px, py, s, plot);
    if (s.style != Style::line) fillMarkers(cr, px, py, s.marker_radius_px, plot);
  }
  cairo_restore(cr);
}

// Pixels of a rectangle on the surface that carry ink (darker than the grid lines).
long inkedPixels(cairo_surface_t* surface, PixelRect r) {
  cairo_surface_flush(surface);
  const unsigned char* data = cairo_image_surface_get_data(surface);
  if (data == nullptr) return 0;
  const int stride = cairo_image_surface_get_stride(surface);
  const int x0 = std::max(0, r.x0), y0 = std::max(0, r.y0);
  const int x1 = std::min(cairo_image_surface_get_width(surface), r.x1());
  const int y1 = std::min(cairo_image_surface_get_height(surface), r.y1());
  long count = 0;
  for (int y = y0; y < y1; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + static_cast<long>(y) * stride);
    for (int x = x0; x < x1; ++x) {
      const std::uint32_t v = row[x];
      const int darkness = (255 - static_cast<int>((v >> 16) & 0xFF)) +
                           (255 - static_cast<int>((v >> 8) & 0xFF)) +
                           (255 - static_cast<int>(v & 0xFF));
      count += darkness > 100;  // the grid colour has 81, a quarter-covered line pixel more
    }
  }
  return count;
}

void drawLegend(cairo_t* cr, const Chart& chart, const ChartLayout& L) {
  constexpr int kPad = 8, kSwatch = 30, kSwatchGap = 8, kRowGap = 4, kInset = 10;
  std::vector<std::size_t> entries;
  double text_w = 0;
  for (std::size_t i = 0; i < chart.series.size(); ++i)
    if (!chart.series[i].label.empty()) {
      entries.push_back(i);
      text_w = std::max(text_w, textWidth(cr, chart.series[i].label));
    }
  const int line_h = lineHeight(cr);
  const int row_h = line_h + kRowGap;
  const PixelRect& p = L.plot;
  // Only as many rows as fit inside the plot area.
  const int max_rows = std::max(0, (p.h - 2 * kInset - 2 * kPad + kRowGap) / row_h);
  if (static_cast<int>(entries.size()) > max_rows) entries.resize(max_rows);
  if (entries.empty()) return;
  const int box_w = kPad + kSwatch + kSwatchGap + static_cast<int>(std::ceil(text_w)) + kPad;
  const int box_h = kPad + static_cast<int>(entries.size()) * row_h - kRowGap + kPad;

  // Corner covering the fewest drawn data pixels; ties keep the order below.
  const int left = p.x0 + kInset, right = p.x1() - kInset - box_w;
  const int top = p.y0 + kInset, bottom = p.y1() - kInset - box_h;
  const PixelRect candidates[4] = {{right, top, box_w, box_h}, {left, top, box_w, box_h},
                                   {right, bottom, box_w, box_h}, {left, bottom, box_w, box_h}};
  PixelRect box = candidates[0];
  long best = -1;
  for (const PixelRect& c : candidates) {
    const PixelRect inside{std::max(c.x0, p.x0), std::max(c.y0, p.y0),
                           std::min(c.x1(), p.x1()) - std::max(c.x0, p.x0),
                           std::min(c.y1(), p.y1()) - std::max(c.y0, p.y0)};
    const long count = inkedPixels(cairo_get_target(cr), inside);
    if (best < 0 || count < best) {
      best = count;
      box = c;
    }
  }

  setColor(cr, kWhite, 0.9);
  cairo_rectangle(cr, box.x0, box.y0, box.w, box.h);
  cairo_fill(cr);
  setColor(cr, kLegendBorder);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_rectangle(cr, box.x0 + 0.5, box.y0 + 0.5, box.w - 1, box.h - 1);
  cairo_stroke(cr);
  cairo_font_extents_t fe;
  cairo_font_extents(cr, &fe);
  for (std::size_t k = 0; k < entries.size(); ++k) {
    const Series& s = chart.series[entries[k]];
    const int row_top = box.y0 + kPad + static_cast<int>(k) * row_h;
    const double yc = row_top + fe.ascent - 0.5 * (fe.ascent - fe.descent);
    const double x0 = box.x0 + kPad, x1 = x0 + kSwatch;
    setColor(cr, seriesColor(chart, entries[k]));
    if (s.style != Style::points) {
      cairo_move_to(cr, x0 + 1.0, yc);
      cairo_line_to(cr, x1 - 1.0, yc);
      cairo_set_line_width(cr, s.line_width_px);
      setDash(cr, s.dash, s.line_width_px);
      cairo_stroke(cr);
    }
    if (s.style != Style::line) {
      cairo_arc(cr, 0.5 * (x0 + x1), yc, s.marker_radius_px, 0.0, 2.0 * std::numbers::pi);
      cairo_fill(cr);
    }
    drawText(cr, s.label, x1 + kSwatchGap, row_top, kTextColor);
  }
}

// Sets cr's font to the largest size in [kMinFontSize, size_px] at which `text` fits in max_w
// pixels; returns the text, cut with ".." when even the smallest size is too wide.
std::string fitText(cairo_t* cr, const std::string& text, double max_w, double size_px,
                    bool bold = false) {
  for (double size = size_px; size >= kMinFontSize; size -= 1.0) {
    setFont(cr, size, bold);
    if (textWidth(cr, text) <= max_w) return text;
  }
  std::string cut = validUtf8(text);
  while (!cut.empty() && textWidth(cr, cut + "..") > max_w) {
    cut.pop_back();
    while (!cut.empty() && (static_cast<unsigned char>(cut.back()) >> 6) == 0x2) cut.pop_back();
    if (!cut.empty() && static_cast<unsigned char>(cut.back()) >= 0xC0) cut.pop_back();
  }
  return cut + "..";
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

ChartLayout layoutChart(cairo_t* cr, const Chart& chart, PixelRect area, int min_left_margin) {
  ChartLayout L;
  L.area = area;
  double xlo, xhi, ylo, yhi;
  autoRange(chart, true, xlo, xhi);
  autoRange(chart, false, ylo, yhi);

  setFont(cr, kTitleSize, true);
  const int title_h = lineHeight(cr);
  setFont(cr, kFontSize);
  const int h = lineHeight(cr);
  const int top = kOuterPad + (chart.title.empty() ? 4 : title_h + 10);
  const int bottom = 1 + kTickLen + kTickGap + h + (chart.x_label.empty() ? 0 : kLabelGap + h) +
                     kOuterPad;
  const int plot_h = std::max(10, area.h - top - bottom);
  L.y = makeAxis(cr, ylo, yhi, plot_h, 55, false);

  const int y_label_w = chart.y_label.empty() ? 0 : h + kLabelGap;
  L.left_margin =
      std::max(min_left_margin, kOuterPad + y_label_w +
                                    static_cast<int>(std::ceil(maxLabelWidth(cr, L.y.labels))) +
                                    kTickGap + kTickLen + 1);
  // Right margin: room for half of the last x tick label.
  int right = 24;
  int plot_w = std::max(10, area.w - L.left_margin - right);
  for (int pass = 0; pass < 2; ++pass) {
    L.x = makeAxis(cr, xlo, xhi, plot_w, 110, true);
    if (!L.x.labels.empty()) {
      const double last_px = (L.x.ticks.values.back() - xlo) / (xhi - xlo) * plot_w;
      const int overhang = static_cast<int>(
          std::ceil(last_px + textWidth(cr, L.x.labels.back()) / 2.0 + kOuterPad - plot_w));
      right = std::max(right, overhang);
    }
    plot_w = std::max(10, area.w - L.left_margin - right);
  }
  L.plot = {area.x0 + L.left_margin, area.y0 + top, plot_w, plot_h};
  return L;
}

void renderChart(cairo_t* cr, const Chart& chart, const ChartLayout& L) {
  const Mapper m{L};
  const PixelRect& p = L.plot;
  setFont(cr, kFontSize);
  const int h = lineHeight(cr);
  drawGridAndTicks(cr, L, m);
  drawSeries(cr, chart, m, p);
  if (!hasDrawableData(chart))
    drawText(cr, "no data", p.x0 + p.w / 2, p.y0 + p.h / 2 - h / 2, kMutedText, Anchor::center);

  setColor(cr, kFrameColor);
  cairo_set_line_width(cr, 1.0);
  cairo_set_dash(cr, nullptr, 0, 0.0);
  cairo_rectangle(cr, p.x0 - 0.5, p.y0 - 0.5, p.w + 1, p.h + 1);  // the pixels around the plot
  cairo_stroke(cr);
  if (hasLegend(chart)) drawLegend(cr, chart, L);

  if (!chart.title.empty()) {
    const std::string t = fitText(cr, chart.title, L.area.w - 2 * kOuterPad - 1, kTitleSize, true);
    const double half_w = textWidth(cr, t) / 2;
    const double cx = std::clamp(p.x0 + p.w / 2.0, L.area.x0 + half_w + kOuterPad,
                                 L.area.x1() - half_w - kOuterPad - 1);
    drawText(cr, t, cx, L.area.y0 + kOuterPad, kTitleColor, Anchor::center);
  }
  if (!chart.x_label.empty()) {
    const std::string t = fitText(cr, chart.x_label, p.w, kFontSize);
    drawText(cr, t, p.x0 + p.w / 2.0, p.y1() + 1 + kTickLen + kTickGap + h + kLabelGap,
             kTextColor, Anchor::center);
  }
  if (!chart.y_label.empty()) {
    const std::string t = fitText(cr, chart.y_label, p.h, kFontSize);
    // Rotated 90 degrees counter-clockwise (reads bottom to top), centred on the plot's height.
    cairo_save(cr);
    cairo_translate(cr, L.area.x0 + kOuterPad, p.y0 + p.h / 2.0);
    cairo_rotate(cr, -std::numbers::pi / 2);
    drawText(cr, t, 0.0, 0.0, kTextColor, Anchor::center);
    cairo_restore(cr);
  }
}

}  // namespace walk::plot
