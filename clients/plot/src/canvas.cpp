// Canvas pixel operations and coverage compositing.
#include "canvas.hpp"

#include <algorithm>

namespace walk::plot {

Canvas::Canvas(int width, int height, Rgb background)
    : width_(width), height_(height),
      rgb_(static_cast<std::size_t>(width) * height * 3, background.r) {
  if (background.r == background.g && background.g == background.b) return;  // grey: done
  for (std::size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = background.r;
    rgb_[i + 1] = background.g;
    rgb_[i + 2] = background.b;
  }
}

void Canvas::blend(int x, int y, Rgb c, float alpha) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_ || alpha <= 0.0f) return;
  std::uint8_t* p = &rgb_[(static_cast<std::size_t>(y) * width_ + x) * 3];
  if (alpha >= 1.0f) {
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
    return;
  }
  auto mix = [alpha](std::uint8_t dst, std::uint8_t src) {
    return static_cast<std::uint8_t>(dst + (static_cast<float>(src) - dst) * alpha + 0.5f);
  };
  p[0] = mix(p[0], c.r);
  p[1] = mix(p[1], c.g);
  p[2] = mix(p[2], c.b);
}

void Canvas::fillRect(PixelRect r, Rgb c, float alpha) {
  const int x0 = std::max(0, r.x0), x1 = std::min(width_, r.x1());
  const int y0 = std::max(0, r.y0), y1 = std::min(height_, r.y1());
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) blend(x, y, c, alpha);
}

void Canvas::strokeRect(PixelRect r, Rgb c) {
  fillRect({r.x0, r.y0, r.w, 1}, c);
  fillRect({r.x0, r.y1() - 1, r.w, 1}, c);
  fillRect({r.x0, r.y0, 1, r.h}, c);
  fillRect({r.x1() - 1, r.y0, 1, r.h}, c);
}

void Canvas::drawText(std::string_view text, int x, int y, int scale, Rgb c, TextAnchor anchor) {
  if (text.empty()) return;
  const TextBitmap bm = renderText(text, scale);
  int left = x;
  if (anchor == TextAnchor::center) left = x - bm.width / 2;
  if (anchor == TextAnchor::right) left = x - bm.width;
  for (int r = 0; r < bm.height; ++r)
    for (int col = 0; col < bm.width; ++col)
      if (const std::uint8_t a = bm.alpha[r * bm.width + col])
        blend(left + col, y + r, c, a / 255.0f);
}

void Canvas::drawTextVertical(std::string_view text, int cx, int cy, int scale, Rgb c) {
  if (text.empty()) return;
  const TextBitmap bm = renderText(text, scale);
  // Rotation by +90 degrees: bitmap (col, row) -> canvas (left + row, bottom - col).
  const int left = cx - bm.height / 2;
  const int bottom = cy + bm.width / 2;
  for (int r = 0; r < bm.height; ++r)
    for (int col = 0; col < bm.width; ++col)
      if (const std::uint8_t a = bm.alpha[r * bm.width + col])
        blend(left + r, bottom - col, c, a / 255.0f);
}

CoverageMask::CoverageMask(PixelRect clip)
    : clip_(clip),
      cov_(static_cast<std::size_t>(std::max(0, clip.w)) * std::max(0, clip.h), 0),
      row_lo_(std::max(0, clip.h), std::max(0, clip.w)),
      row_hi_(std::max(0, clip.h), 0) {}

void CoverageMask::compositeAndClear(Canvas& canvas, Rgb c, std::vector<std::uint8_t>* occupied) {
  constexpr std::uint8_t kOccupied = 64;  // coverage above 1/4
  for (int row = 0; row < clip_.h; ++row) {
    if (row_lo_[row] >= row_hi_[row]) continue;
    std::uint8_t* cov = &cov_[static_cast<std::size_t>(row) * clip_.w];
    for (int col = row_lo_[row]; col < row_hi_[row]; ++col) {
      const std::uint8_t v = cov[col];
      if (v == 0) continue;
      canvas.blend(clip_.x0 + col, clip_.y0 + row, c, v == 255 ? 1.0f : v * (1.0f / 255.0f));
      if (occupied != nullptr && v > kOccupied)
        (*occupied)[static_cast<std::size_t>(row) * clip_.w + col] = 1;
      cov[col] = 0;
    }
    row_lo_[row] = clip_.w;
    row_hi_[row] = 0;
  }
}

}  // namespace walk::plot
