// PNG encoder pieces: checksums against published values, deflate round trips through an
// independent inflate, and exact pixel round trips.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "png_reader.hpp"
#include "walk/plot/png_encoder.hpp"

namespace wp = walk::plot;
using walk::plot::test::decodePng;
using walk::plot::test::zlibDecompress;

namespace {

std::vector<std::uint8_t> bytesOf(const std::string& s) { return {s.begin(), s.end()}; }

}  // namespace

TEST(PlotChecksums, Crc32MatchesCheckValue) {
  EXPECT_EQ(wp::crc32(bytesOf("123456789")), 0xCBF43926u);  // CRC-32/ISO-HDLC check value
  EXPECT_EQ(wp::crc32(bytesOf("")), 0u);
  const auto iend = bytesOf("IEND");
  EXPECT_EQ(wp::crc32(iend), 0xAE426082u);  // the CRC every PNG file ends with
}

TEST(PlotChecksums, Crc32Continues) {
  const auto a = bytesOf("12345"), b = bytesOf("6789");
  EXPECT_EQ(wp::crc32(b, wp::crc32(a)), 0xCBF43926u);
}

TEST(PlotChecksums, Adler32MatchesKnownValues) {
  EXPECT_EQ(wp::adler32(bytesOf("Wikipedia")), 0x11E60398u);
  EXPECT_EQ(wp::adler32(bytesOf("")), 1u);
  // Long input crosses the deferred-modulo boundary (5552 bytes) many times.
  std::vector<std::uint8_t> big(100000, 0xFF);
  EXPECT_EQ(wp::adler32(big), walk::plot::test::referenceAdler32(big));
}

TEST(PlotDeflate, RoundTripsVariedInputs) {
  std::mt19937 rng(7);
  std::vector<std::vector<std::uint8_t>> inputs;
  inputs.push_back({});
  inputs.push_back({42});
  inputs.push_back(bytesOf("abcabcabcabcabcabcabcabc hello hello hello"));
  std::vector<std::uint8_t> random(50000);
  for (auto& b : random) b = static_cast<std::uint8_t>(rng());
  inputs.push_back(random);
  inputs.push_back(std::vector<std::uint8_t>(200000, 0));  // long run: 258-byte matches
  std::vector<std::uint8_t> mixed;  // repeats at distances up to and beyond the 32 KiB window
  for (int block = 0; block < 40; ++block) {
    const int len = 100 + static_cast<int>(rng() % 3000);
    for (int i = 0; i < len; ++i)
      mixed.push_back(static_cast<std::uint8_t>(rng() % 4 == 0 ? rng() : 'a' + block % 5));
    if (mixed.size() > 40000) mixed.insert(mixed.end(), mixed.begin(), mixed.begin() + 1000);
  }
  inputs.push_back(mixed);
  for (const auto& in : inputs) {
    const auto z = wp::zlibCompress(in);
    EXPECT_EQ(zlibDecompress(z), in) << "input of " << in.size() << " bytes";
  }
}

TEST(PlotDeflate, CompressesRunsStrongly) {
  const std::vector<std::uint8_t> zeros(1 << 20, 0);
  EXPECT_LT(wp::zlibCompress(zeros).size(), 10000u);  // ~ 2 bytes per 258-byte match
}

TEST(PlotPngEncoder, RoundTripsPixelsExactly) {
  std::mt19937 rng(3);
  const int w = 37, h = 23;  // odd sizes; noise and gradients exercise every filter type
  std::vector<std::uint8_t> rgb(w * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = &rgb[(y * w + x) * 3];
      p[0] = static_cast<std::uint8_t>(x * 7);
      p[1] = static_cast<std::uint8_t>(y < 10 ? y * 11 : rng());
      p[2] = static_cast<std::uint8_t>((x + y) * 5);
    }
  const auto png = decodePng(wp::encodePng(rgb, w, h));
  EXPECT_EQ(png.width, w);
  EXPECT_EQ(png.height, h);
  EXPECT_EQ(png.chunks, (std::vector<std::string>{"IHDR", "IDAT", "IEND"}));
  EXPECT_EQ(png.rgb, rgb);
}

TEST(PlotPngEncoder, RejectsWrongBufferSize) {
  std::vector<std::uint8_t> rgb(10 * 10 * 3 - 1);
  EXPECT_THROW(wp::encodePng(rgb, 10, 10), std::invalid_argument);
  EXPECT_THROW(wp::encodePng(rgb, 0, 10), std::invalid_argument);
}
