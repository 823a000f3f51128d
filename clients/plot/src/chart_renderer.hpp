// Lays out and draws one chart (axes, grid, ticks, labels, series, legend) into a canvas area.
#pragma once

#include <string>
#include <vector>

#include "canvas.hpp"
#include "walk/plot/png_plot.hpp"
#include "walk/plot/ticks.hpp"

namespace walk::plot {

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

// Layout inside `area`; the plot's left edge is at least `min_left_margin` from area.x0 (used to
// align stacked panels).
ChartLayout layoutChart(const Chart& chart, PixelRect area, int min_left_margin = 0);

void renderChart(Canvas& canvas, const Chart& chart, const ChartLayout& layout);

}  // namespace walk::plot
