// Public entry points: input validation, rendering of one or more stacked charts with cairo, PNG
// file output (cairo's encoder).
#include "walk/plot/png_plot.hpp"

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include <cairo.h>

#include "chart_renderer.hpp"

namespace walk::plot {
namespace {

constexpr int kMinWidth = 200, kMinHeight = 200, kMinPanelHeight = 150, kMaxSide = 16384;

// Matplotlib's "tab10" palette: distinct hues that stay apart for common colour-vision deficits.
constexpr std::array<Rgb, 10> kPalette = {{{31, 119, 180},
                                           {255, 127, 14},
                                           {44, 160, 44},
                                           {214, 39, 40},
                                           {148, 103, 189},
                                           {140, 86, 75},
                                           {227, 119, 194},
                                           {127, 127, 127},
                                           {188, 189, 34},
                                           {23, 190, 207}}};

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("walk::plot::writePng('" + path + "'): " + what);
}

std::string chartName(const Chart& chart, std::size_t panel, bool multi) {
  std::string name = multi ? "panel " + std::to_string(panel) : std::string("chart");
  if (!chart.title.empty()) name += " '" + chart.title + "'";
  return name;
}

void checkRange(const std::string& path, const std::string& where,
                const std::optional<AxisRange>& r, const char* axis) {
  if (!r) return;
  if (!std::isfinite(r->min) || !std::isfinite(r->max) || !(r->min < r->max))
    fail(path, where + ": " + axis + "_range [" + std::to_string(r->min) + ", " +
                   std::to_string(r->max) + "] must be finite with min < max");
}

void checkChart(const std::string& path, const Chart& chart, std::size_t panel, bool multi) {
  const std::string where = chartName(chart, panel, multi);
  checkRange(path, where, chart.x_range, "x");
  checkRange(path, where, chart.y_range, "y");
  for (std::size_t i = 0; i < chart.series.size(); ++i) {
    const Series& s = chart.series[i];
    const std::string name = where + ", series " + std::to_string(i) + " '" + s.label + "'";
    if (s.x.size() != s.y.size())
      fail(path, name + ": x has " + std::to_string(s.x.size()) + " values but y has " +
                     std::to_string(s.y.size()));
    if (!(s.line_width_px > 0.0 && s.line_width_px <= 20.0))
      fail(path, name + ": line_width_px " + std::to_string(s.line_width_px) +
                     " is outside (0, 20]");
    if (!(s.marker_radius_px > 0.0 && s.marker_radius_px <= 20.0))
      fail(path, name + ": marker_radius_px " + std::to_string(s.marker_radius_px) +
                     " is outside (0, 20]");
  }
}

void checkSize(const std::string& path, const char* name, int value, int min) {
  if (value < min || value > kMaxSide)
    fail(path, std::string(name) + " " + std::to_string(value) + " is outside [" +
                   std::to_string(min) + ", " + std::to_string(kMaxSide) + "]");
}

// cairo's PNG stream callback: writes to the FILE*, keeping the first errno of a failure.
struct PngSink {
  std::FILE* file = nullptr;
  std::size_t bytes = 0;
  int error = 0;
};

cairo_status_t writeChunk(void* closure, const unsigned char* data, unsigned int length) {
  auto* sink = static_cast<PngSink*>(closure);
  const std::size_t n = std::fwrite(data, 1, length, sink->file);
  sink->bytes += n;
  if (n == length) return CAIRO_STATUS_SUCCESS;
  if (sink->error == 0) sink->error = errno;
  return CAIRO_STATUS_WRITE_ERROR;
}

// Owns a cairo surface and its context.
struct Drawing {
  cairo_surface_t* surface;
  cairo_t* cr;
  Drawing(int w, int h)
      : surface(cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h)), cr(cairo_create(surface)) {}
  ~Drawing() {
    cairo_destroy(cr);
    cairo_surface_destroy(surface);
  }
  Drawing(const Drawing&) = delete;
  Drawing& operator=(const Drawing&) = delete;
};

void renderAndWrite(const std::string& path, const std::vector<Chart>& panels, int width_px,
                    int panel_height_px) {
  const int height = panel_height_px * static_cast<int>(panels.size());
  Drawing d(width_px, height);
  if (cairo_status(d.cr) != CAIRO_STATUS_SUCCESS)
    fail(path, std::string("cairo image ") + std::to_string(width_px) + " x " +
                   std::to_string(height) + ": " + cairo_status_to_string(cairo_status(d.cr)));
  cairo_set_source_rgb(d.cr, 1.0, 1.0, 1.0);
  cairo_paint(d.cr);
  // Two passes so stacked panels share the left edge of their plot areas.
  int left_margin = 0;
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const PixelRect area{0, static_cast<int>(i) * panel_height_px, width_px, panel_height_px};
    left_margin = std::max(left_margin, layoutChart(d.cr, panels[i], area).left_margin);
  }
  for (std::size_t i = 0; i < panels.size(); ++i) {
    const PixelRect area{0, static_cast<int>(i) * panel_height_px, width_px, panel_height_px};
    renderChart(d.cr, panels[i], layoutChart(d.cr, panels[i], area, left_margin));
  }
  if (cairo_status(d.cr) != CAIRO_STATUS_SUCCESS)
    fail(path, std::string("drawing failed: ") + cairo_status_to_string(cairo_status(d.cr)));

  PngSink sink;
  sink.file = std::fopen(path.c_str(), "wb");
  if (sink.file == nullptr)
    fail(path, std::string("cannot open for writing: ") + std::strerror(errno));
  const cairo_status_t st = cairo_surface_write_to_png_stream(d.surface, writeChunk, &sink);
  const bool closed = std::fclose(sink.file) == 0;
  const int close_errno = errno;
  if (st != CAIRO_STATUS_SUCCESS)
    fail(path, "write failed after " + std::to_string(sink.bytes) + " bytes: " +
                   (sink.error != 0 ? std::strerror(sink.error) : cairo_status_to_string(st)));
  if (!closed) fail(path, std::string("close failed: ") + std::strerror(close_errno));
}

}  // namespace

Rgb paletteColor(std::size_t i) { return kPalette[i % kPalette.size()]; }

void writePng(const std::string& path, const Chart& chart, int width_px, int height_px) {
  checkSize(path, "width_px", width_px, kMinWidth);
  checkSize(path, "height_px", height_px, kMinHeight);
  checkChart(path, chart, 0, false);
  renderAndWrite(path, std::vector<Chart>{chart}, width_px, height_px);
}

void writePng(const std::string& path, const std::vector<Chart>& panels, int width_px,
              int panel_height_px) {
  if (panels.empty()) fail(path, "no panels given");
  checkSize(path, "width_px", width_px, kMinWidth);
  checkSize(path, "panel_height_px", panel_height_px, kMinPanelHeight);
  if (panels.size() * static_cast<std::size_t>(panel_height_px) > kMaxSide * 4u)
    fail(path, std::to_string(panels.size()) + " panels of " + std::to_string(panel_height_px) +
                   " px exceed the height limit of " + std::to_string(kMaxSide * 4) + " px");
  for (std::size_t i = 0; i < panels.size(); ++i) checkChart(path, panels[i], i, true);
  renderAndWrite(path, panels, width_px, panel_height_px);
}

}  // namespace walk::plot
