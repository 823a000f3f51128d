// PNG encoding (RGB, 8 bit) with the library's own zlib/deflate writer, CRC-32 and Adler-32.
// References: RFC 1950 (zlib), RFC 1951 (deflate), PNG specification (ISO/IEC 15948).
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <vector>

namespace walk::plot {

// CRC-32 (ISO 3309 / PNG, reflected polynomial 0xEDB88320). `crc` continues a running value:
// crc32(b, crc32(a)) == crc32(a ++ b).
std::uint32_t crc32(std::span<const std::uint8_t> data, std::uint32_t crc = 0);

// Adler-32 (RFC 1950); `adler` continues a running value (start: 1).
std::uint32_t adler32(std::span<const std::uint8_t> data, std::uint32_t adler = 1);

// zlib stream (RFC 1950) holding one deflate block with fixed Huffman codes and LZ77 matches
// (32 KiB window, hash chains).
std::vector<std::uint8_t> zlibCompress(std::span<const std::uint8_t> data);

// Whole PNG file for an RGB image, rows top to bottom, 3 bytes per pixel
// (rgb.size() == width * height * 3, else std::invalid_argument). Each row gets the PNG filter
// (None/Sub/Up/Average/Paeth) with the smallest sum of absolute residuals.
std::vector<std::uint8_t> encodePng(std::span<const std::uint8_t> rgb, int width, int height);

}  // namespace walk::plot
