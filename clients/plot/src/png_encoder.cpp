// PNG file assembly: signature, IHDR, one IDAT (filtered scanlines, zlib), IEND.
#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "walk/plot/png_encoder.hpp"

namespace walk::plot {
namespace {

constexpr int kBytesPerPixel = 3;

void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  out.push_back(static_cast<std::uint8_t>(v >> 24));
  out.push_back(static_cast<std::uint8_t>(v >> 16));
  out.push_back(static_cast<std::uint8_t>(v >> 8));
  out.push_back(static_cast<std::uint8_t>(v));
}

void putChunk(std::vector<std::uint8_t>& out, const char type[4],
              std::span<const std::uint8_t> payload) {
  putU32(out, static_cast<std::uint32_t>(payload.size()));
  const std::size_t type_at = out.size();
  out.insert(out.end(), type, type + 4);
  out.insert(out.end(), payload.begin(), payload.end());
  // The CRC covers chunk type and data, not the length.
  putU32(out, crc32(std::span<const std::uint8_t>(out.data() + type_at, 4 + payload.size())));
}

inline std::uint8_t paeth(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return static_cast<std::uint8_t>(a);
  if (pb <= pc) return static_cast<std::uint8_t>(b);
  return static_cast<std::uint8_t>(c);
}

// Residuals of `row` for one PNG filter type (0..4) into `out`; `up` is the previous row
// (all zero for the first row). Returns the sum of |residual| read as signed bytes.
// One loop per type so the compiler can vectorise each.
long filterRow(int type, const std::uint8_t* row, const std::uint8_t* up, std::size_t n,
               std::uint8_t* out) {
  const std::size_t bpp = kBytesPerPixel;
  switch (type) {
    case 0:
      std::copy(row, row + n, out);
      break;
    case 1:
      for (std::size_t i = 0; i < bpp; ++i) out[i] = row[i];
      for (std::size_t i = bpp; i < n; ++i)
        out[i] = static_cast<std::uint8_t>(row[i] - row[i - bpp]);
      break;
    case 2:
      for (std::size_t i = 0; i < n; ++i) out[i] = static_cast<std::uint8_t>(row[i] - up[i]);
      break;
    case 3:
      for (std::size_t i = 0; i < bpp; ++i) out[i] = static_cast<std::uint8_t>(row[i] - up[i] / 2);
      for (std::size_t i = bpp; i < n; ++i)
        out[i] = static_cast<std::uint8_t>(row[i] - (row[i - bpp] + up[i]) / 2);
      break;
    default:
      for (std::size_t i = 0; i < bpp; ++i) out[i] = static_cast<std::uint8_t>(row[i] - up[i]);
      for (std::size_t i = bpp; i < n; ++i)
        out[i] = static_cast<std::uint8_t>(row[i] - paeth(row[i - bpp], up[i], up[i - bpp]));
      break;
  }
  long cost = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const int r = out[i];
    cost += r < 128 ? r : 256 - r;
  }
  return cost;
}

}  // namespace

std::vector<std::uint8_t> encodePng(std::span<const std::uint8_t> rgb, int width, int height) {
  if (width <= 0 || height <= 0)
    throw std::invalid_argument("encodePng: image size " + std::to_string(width) + "x" +
                                std::to_string(height) + " is not positive");
  const std::size_t stride = static_cast<std::size_t>(width) * kBytesPerPixel;
  if (rgb.size() != stride * static_cast<std::size_t>(height))
    throw std::invalid_argument("encodePng: " + std::to_string(rgb.size()) +
                                " bytes given for a " + std::to_string(width) + "x" +
                                std::to_string(height) + " RGB image (expected " +
                                std::to_string(stride * height) + ")");

  // Filtered scanlines: one filter-type byte, then the residuals.
  std::vector<std::uint8_t> filtered((stride + 1) * height);
  std::vector<std::uint8_t> zeros(stride, 0), trial(stride);
  for (int y = 0; y < height; ++y) {
    const std::uint8_t* row = rgb.data() + stride * y;
    const std::uint8_t* up = y > 0 ? row - stride : zeros.data();
    std::uint8_t* dst = filtered.data() + (stride + 1) * y;
    if (y > 0 && std::equal(row, row + stride, up)) {  // Up filter: all zero, cannot be beaten
      dst[0] = 2;
      std::fill(dst + 1, dst + 1 + stride, 0);
      continue;
    }
    long best_cost = filterRow(0, row, up, stride, dst + 1);
    dst[0] = 0;
    for (int type = 1; type <= 4 && best_cost > 0; ++type) {
      const long cost = filterRow(type, row, up, stride, trial.data());
      if (cost < best_cost) {
        best_cost = cost;
        dst[0] = static_cast<std::uint8_t>(type);
        std::copy(trial.begin(), trial.end(), dst + 1);
      }
    }
  }

  std::vector<std::uint8_t> png = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  std::vector<std::uint8_t> ihdr;
  putU32(ihdr, static_cast<std::uint32_t>(width));
  putU32(ihdr, static_cast<std::uint32_t>(height));
  ihdr.push_back(8);  // bit depth
  ihdr.push_back(2);  // colour type: truecolour RGB
  ihdr.push_back(0);  // compression: deflate
  ihdr.push_back(0);  // filter method 0 (adaptive, five types)
  ihdr.push_back(0);  // no interlace
  putChunk(png, "IHDR", ihdr);
  putChunk(png, "IDAT", zlibCompress(filtered));
  putChunk(png, "IEND", {});
  return png;
}

}  // namespace walk::plot
