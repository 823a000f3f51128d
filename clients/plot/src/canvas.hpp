// RGB raster with alpha blending, rectangles, text blits, and a coverage mask for
// compositing anti-aliased shapes in one pass.
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

#include "font.hpp"
#include "walk/plot/png_plot.hpp"

namespace walk::plot {

// Integer pixel rectangle [x0, x0 + w) x [y0, y0 + h).
struct PixelRect {
  int x0 = 0, y0 = 0, w = 0, h = 0;
  int x1() const { return x0 + w; }
  int y1() const { return y0 + h; }
};

enum class TextAnchor { left, center, right };

class Canvas {
 public:
  Canvas(int width, int height, Rgb background);

  int width() const { return width_; }
  int height() const { return height_; }
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }

  // c blended over the pixel with opacity alpha in [0, 1]; outside pixels are ignored.
  void blend(int x, int y, Rgb c, float alpha);
  void fillRect(PixelRect r, Rgb c, float alpha = 1.0f);
  void strokeRect(PixelRect r, Rgb c);  // 1-px outline on the rectangle's edge pixels

  // Text with its top edge at y; x is the anchor point (left edge, centre, right edge).
  void drawText(std::string_view text, int x, int y, int scale, Rgb c,
                TextAnchor anchor = TextAnchor::left);
  // Text rotated 90 degrees counter-clockwise (reads bottom to top), centred on (cx, cy).
  void drawTextVertical(std::string_view text, int cx, int cy, int scale, Rgb c);

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;
};

// Per-pixel coverage (8 bit) over a clip rectangle; shapes are accumulated with max() so
// overlapping segments of one polyline do not darken their joints, then composited once.
// Touched columns are tracked per row, so compositing visits only drawn spans.
class CoverageMask {
 public:
  explicit CoverageMask(PixelRect clip);

  const PixelRect& clip() const { return clip_; }
  // Canvas pixel (x, y) must lie inside clip(); coverage in [0, 1].
  void accumulate(int x, int y, float coverage) {
    const int row = y - clip_.y0, col = x - clip_.x0;
    std::uint8_t& v = cov_[static_cast<std::size_t>(row) * clip_.w + col];
    const auto c = static_cast<std::uint8_t>(coverage * 255.0f + 0.5f);
    if (c > v) v = c;
    if (col < row_lo_[row]) row_lo_[row] = col;
    if (col >= row_hi_[row]) row_hi_[row] = col + 1;
  }
  // Blends colour c with the accumulated coverage onto the canvas and clears the mask.
  // When `occupied` (clip-sized, row-major) is given, pixels with coverage > 0.25 are set to 1.
  void compositeAndClear(Canvas& canvas, Rgb c, std::vector<std::uint8_t>* occupied = nullptr);

 private:
  PixelRect clip_;
  std::vector<std::uint8_t> cov_;
  std::vector<int> row_lo_, row_hi_;  // touched columns [lo, hi) per row, clip coordinates
};

}  // namespace walk::plot
