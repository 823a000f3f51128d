// Embedded bitmap font: printable ASCII 32..126, 5x7 cells plus 2 descender rows,
// proportional advance (digits are tabular, all 5 wide).
#pragma once

#include <cstdint>
#include <string_view>
#include <vector>

namespace walk::plot {

inline constexpr int kGlyphRows = 9;    // 7 above the baseline, 2 descender rows
inline constexpr int kGlyphAscent = 7;

// Coverage image, row-major, 255 = ink.
struct TextBitmap {
  int width = 0, height = 0;
  std::vector<std::uint8_t> alpha;
};

// Pixel width of `text` at `scale` (>= 1). Characters outside 32..126 render as '?'.
int textWidth(std::string_view text, int scale);

// Height of a line of text at `scale`: kGlyphRows * scale.
inline int textHeight(int scale) { return kGlyphRows * scale; }

// Renders `text`. Scale 2 uses the Scale2x (EPX) rule so diagonals stay smooth; other scales
// replicate pixels.
TextBitmap renderText(std::string_view text, int scale);

}  // namespace walk::plot
