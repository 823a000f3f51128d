// Line charts written as PNG files, drawn and encoded with cairo (no external processes).
//
//   walk::plot::Chart c{"COG and ZMP", "t [s]", "x [m]", {{"COG", t, cog_x}, {"ZMP", t, zmp_x}}};
//   walk::plot::writePng("cog_zmp.png", c);
//
// Rendering: white background, grid at "nice" ticks (1, 2, 5 x 10^k), tick labels, axis labels
// (y-label rotated), title, legend with colour swatches, anti-aliased 2-px lines clipped to the
// plot area, text in fontconfig's sans-serif face. Non-finite values (NaN, inf) in x or y break
// a line (gap). Axes auto-range over all finite data with a small margin (limited to +-1e300)
// unless Chart::x_range / y_range fix them.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace walk::plot {

// 8-bit sRGB colour.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

enum class Style { line, points, line_points };
enum class Dash { solid, dashed, dotted };

struct Series {
  std::string label;            // legend text; series with an empty label are not in the legend
  std::vector<double> x, y;     // same length; non-finite entries make a gap
  // Optional extras (defaults keep Series{label, x, y} working):
  Style style = Style::line;
  Dash dash = Dash::solid;
  std::optional<Rgb> color{};   // default: palette colour by series index
  double line_width_px = 2.0;   // line width, (0, 20]
  double marker_radius_px = 3.0;  // for Style::points / line_points, (0, 20]
};

// Closed axis interval; min < max, both finite.
struct AxisRange {
  double min = 0.0, max = 1.0;
};

struct Chart {
  std::string title, x_label, y_label;
  std::vector<Series> series;
  // Optional extras:
  std::optional<AxisRange> x_range{};  // fixed axis range instead of auto-ranging
  std::optional<AxisRange> y_range{};
  bool legend = true;                  // draw the legend box (when any series has a label)
};

// Writes one chart. Throws std::runtime_error naming the path on I/O failure, and on invalid
// input (x/y size mismatch names the series, bad ranges / sizes name the value).
// width_px, height_px in [200, 16384].
void writePng(const std::string& path, const Chart& chart, int width_px = 1000,
              int height_px = 600);

// Writes panels stacked vertically (each with its own axes), image height =
// panels.size() * panel_height_px. panels must not be empty; panel_height_px in [150, 16384].
void writePng(const std::string& path, const std::vector<Chart>& panels, int width_px = 1000,
              int panel_height_px = 400);

// The colour the i-th series gets by default (a 10-colour palette, repeating).
Rgb paletteColor(std::size_t i);

}  // namespace walk::plot
