// Lays out and draws one chart (axes, grid, ticks, labels, series, legend) with cairo into a
// panel of an image surface.
#pragma once

#include <cairo.h>

#include <string>
#include <vector>

#include "walk/plot/png_plot.hpp"
#include "walk/plot/ticks.hpp"

namespace walk::plot {

// Integer pixel rectangle [x0, x0 + w) x [y0, y0 + h).
struct PixelRect {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  int x1() const { return x0 + w; }
  int y1() const { return y0 + h; }
};

struct AxisLayout {
  double lo = 0.0, hi = 1.0;  // data interval shown
  Ticks ticks;
  std::vector<std::string> labels;
};

struct ChartLayout {
  PixelRect area;  // the whole panel
  PixelRect plot;  // the data area (inside the frame)
  AxisLayout x, y;
  int left_margin = 0;  // area.x0 .. plot.x0
};

// Data interval for one axis: the fixed range if given, else the finite data extent plus a
// small margin; a zero-width extent is widened, no data gives [0, 1].
void autoRange(const Chart& chart, bool x_axis, double& lo, double& hi);

// Layout inside `area`, with text measured by cr's font; the plot's left edge is at least
// `min_left_margin` from area.x0 (used to align stacked panels).
ChartLayout layoutChart(cairo_t* cr, const Chart& chart, PixelRect area, int min_left_margin = 0);

// Draws into the image surface behind cr (an RGB24 or ARGB32 image surface: the legend placement
// reads its pixels back).
void renderChart(cairo_t* cr, const Chart& chart, const ChartLayout& layout);

}  // namespace walk::plot
