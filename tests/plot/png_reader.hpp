// Minimal, independent PNG reader for the plot tests: chunk walk with CRC check, a small inflate
// (stored, fixed and dynamic Huffman blocks, after RFC 1951 / zlib's "puff"), Adler-32 check,
// and the five PNG scanline filters. Supports only 8-bit RGB, non-interlaced.
#pragma once

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <stdexcept>
#include <string>
#include <vector>

namespace walk::plot::test {

inline std::uint32_t referenceCrc32(const std::uint8_t* p, std::size_t n) {
  std::uint32_t c = 0xFFFFFFFFu;
  for (std::size_t i = 0; i < n; ++i) {
    c ^= p[i];
    for (int k = 0; k < 8; ++k) c = (c >> 1) ^ (0xEDB88320u & (0u - (c & 1u)));
  }
  return c ^ 0xFFFFFFFFu;
}

inline std::uint32_t referenceAdler32(const std::vector<std::uint8_t>& d) {
  std::uint32_t a = 1, b = 0;
  for (std::uint8_t v : d) {
    a = (a + v) % 65521;
    b = (b + a) % 65521;
  }
  return (b << 16) | a;
}

class Inflater {
 public:
  Inflater(const std::uint8_t* data, std::size_t size) : in_(data), size_(size) {}

  std::vector<std::uint8_t> run() {
    int last = 0;
    do {
      last = bits(1);
      const int type = bits(2);
      if (type == 0) stored();
      else if (type == 1) fixed();
      else if (type == 2) dynamic();
      else throw std::runtime_error("inflate: invalid block type 3");
    } while (!last);
    return std::move(out_);
  }
  std::size_t bytesConsumed() const { return pos_; }

 private:
  struct Huffman {
    std::array<short, 16> count{};
    std::array<short, 320> symbol{};
  };

  int bits(int need) {
    long val = bitbuf_;
    while (bitcnt_ < need) {
      if (pos_ >= size_) throw std::runtime_error("inflate: input ends early");
      val |= static_cast<long>(in_[pos_++]) << bitcnt_;
      bitcnt_ += 8;
    }
    bitbuf_ = static_cast<int>(val >> need);
    bitcnt_ -= need;
    return static_cast<int>(val & ((1L << need) - 1));
  }

  void stored() {
    bitbuf_ = 0;
    bitcnt_ = 0;
    if (pos_ + 4 > size_) throw std::runtime_error("inflate: stored header cut");
    const unsigned len = in_[pos_] | (in_[pos_ + 1] << 8);
    const unsigned nlen = in_[pos_ + 2] | (in_[pos_ + 3] << 8);
    if (len != (~nlen & 0xFFFFu)) throw std::runtime_error("inflate: stored length check");
    pos_ += 4;
    if (pos_ + len > size_) throw std::runtime_error("inflate: stored data cut");
    out_.insert(out_.end(), in_ + pos_, in_ + pos_ + len);
    pos_ += len;
  }

  int decode(const Huffman& h) {
    int code = 0, first = 0, index = 0;
    for (int len = 1; len < 16; ++len) {
      code |= bits(1);
      const int count = h.count[len];
      if (code - count < first) return h.symbol[index + (code - first)];
      index += count;
      first += count;
      first <<= 1;
      code <<= 1;
    }
    throw std::runtime_error("inflate: bad Huffman code");
  }

  static void construct(Huffman& h, const short* length, int n) {
    h.count.fill(0);
    for (int s = 0; s < n; ++s) h.count[length[s]]++;
    std::array<short, 16> offs{};
    for (int len = 1; len < 15; ++len) offs[len + 1] = offs[len] + h.count[len];
    for (int s = 0; s < n; ++s)
      if (length[s] != 0) h.symbol[offs[length[s]]++] = static_cast<short>(s);
  }

  void codes(const Huffman& lencode, const Huffman& distcode) {
    static constexpr short kLBase[29] = {3,  4,  5,  6,  7,  8,  9,  10,  11,  13,
                                         15, 17, 19, 23, 27, 31, 35, 43,  51,  59,
                                         67, 83, 99, 115, 131, 163, 195, 227, 258};
    static constexpr short kLExt[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                        2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
    static constexpr short kDBase[30] = {1,    2,    3,    4,    5,    7,     9,     13,
                                         17,   25,   33,   49,   65,   97,    129,   193,
                                         257,  385,  513,  769,  1025, 1537,  2049,  3073,
                                         4097, 6145, 8193, 12289, 16385, 24577};
    static constexpr short kDExt[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                        6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
    for (;;) {
      int symbol = decode(lencode);
      if (symbol < 256) {
        out_.push_back(static_cast<std::uint8_t>(symbol));
      } else if (symbol == 256) {
        return;
      } else {
        symbol -= 257;
        if (symbol >= 29) throw std::runtime_error("inflate: bad length symbol");
        const int len = kLBase[symbol] + bits(kLExt[symbol]);
        const int ds = decode(distcode);
        if (ds >= 30) throw std::runtime_error("inflate: bad distance symbol");
        const std::size_t dist = kDBase[ds] + bits(kDExt[ds]);
        if (dist > out_.size()) throw std::runtime_error("inflate: distance too far back");
        for (int i = 0; i < len; ++i) out_.push_back(out_[out_.size() - dist]);
      }
    }
  }

  void fixed() {
    short lengths[288 + 30];
    int s = 0;
    for (; s < 144; ++s) lengths[s] = 8;
    for (; s < 256; ++s) lengths[s] = 9;
    for (; s < 280; ++s) lengths[s] = 7;
    for (; s < 288; ++s) lengths[s] = 8;
    Huffman lencode, distcode;
    construct(lencode, lengths, 288);
    for (s = 0; s < 30; ++s) lengths[s] = 5;
    construct(distcode, lengths, 30);
    codes(lencode, distcode);
  }

  void dynamic() {
    static constexpr short kOrder[19] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                         11, 4,  12, 3, 13, 2, 14, 1, 15};
    const int nlen = bits(5) + 257, ndist = bits(5) + 1, ncode = bits(4) + 4;
    short lengths[320] = {};
    for (int i = 0; i < ncode; ++i) lengths[kOrder[i]] = static_cast<short>(bits(3));
    Huffman lencode, distcode;
    construct(lencode, lengths, 19);
    int index = 0;
    while (index < nlen + ndist) {
      int symbol = decode(lencode);
      if (symbol < 16) {
        lengths[index++] = static_cast<short>(symbol);
        continue;
      }
      short len = 0;
      int repeat = 0;
      if (symbol == 16) {
        if (index == 0) throw std::runtime_error("inflate: repeat with no length");
        len = lengths[index - 1];
        repeat = 3 + bits(2);
      } else if (symbol == 17) {
        repeat = 3 + bits(3);
      } else {
        repeat = 11 + bits(7);
      }
      if (index + repeat > nlen + ndist) throw std::runtime_error("inflate: too many lengths");
      while (repeat--) lengths[index++] = len;
    }
    construct(lencode, lengths, nlen);
    construct(distcode, lengths + nlen, ndist);
    codes(lencode, distcode);
  }

  const std::uint8_t* in_;
  std::size_t size_;
  std::size_t pos_ = 0;
  int bitbuf_ = 0, bitcnt_ = 0;
  std::vector<std::uint8_t> out_;
};

// zlib stream -> bytes; checks header and Adler-32 trailer.
inline std::vector<std::uint8_t> zlibDecompress(const std::vector<std::uint8_t>& z) {
  if (z.size() < 6) throw std::runtime_error("zlib: stream too short");
  if ((z[0] & 0x0F) != 8) throw std::runtime_error("zlib: method is not deflate");
  if (((z[0] << 8) | z[1]) % 31 != 0) throw std::runtime_error("zlib: header check fails");
  if (z[1] & 0x20) throw std::runtime_error("zlib: preset dictionary not supported");
  Inflater inf(z.data() + 2, z.size() - 2);
  std::vector<std::uint8_t> out = inf.run();
  const std::size_t at = 2 + inf.bytesConsumed();
  if (at + 4 > z.size()) throw std::runtime_error("zlib: Adler-32 trailer missing");
  const std::uint32_t stored = (std::uint32_t{z[at]} << 24) | (std::uint32_t{z[at + 1]} << 16) |
                               (std::uint32_t{z[at + 2]} << 8) | z[at + 3];
  if (stored != referenceAdler32(out)) throw std::runtime_error("zlib: Adler-32 mismatch");
  return out;
}

struct DecodedPng {
  int width = 0, height = 0;
  std::vector<std::string> chunks;  // chunk types in file order
  std::vector<std::uint8_t> rgb;    // width * height * 3
  std::array<std::uint8_t, 3> at(int x, int y) const {
    const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
    return {rgb[i], rgb[i + 1], rgb[i + 2]};
  }
};

// Decodes a whole PNG file image; throws std::runtime_error on any defect (signature, CRC,
// header fields, zlib, filter types, data length).
inline DecodedPng decodePng(const std::vector<std::uint8_t>& f) {
  static constexpr std::uint8_t kSig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  if (f.size() < 8 || !std::equal(kSig, kSig + 8, f.begin()))
    throw std::runtime_error("png: bad signature");
  auto u32 = [&](std::size_t at) {
    return (std::uint32_t{f[at]} << 24) | (std::uint32_t{f[at + 1]} << 16) |
           (std::uint32_t{f[at + 2]} << 8) | f[at + 3];
  };
  DecodedPng png;
  std::vector<std::uint8_t> idat;
  std::size_t pos = 8;
  while (pos + 12 <= f.size()) {
    const std::uint32_t len = u32(pos);
    if (pos + 12 + len > f.size()) throw std::runtime_error("png: chunk runs past the end");
    const std::string type(f.begin() + pos + 4, f.begin() + pos + 8);
    if (referenceCrc32(f.data() + pos + 4, 4 + len) != u32(pos + 8 + len))
      throw std::runtime_error("png: CRC mismatch in chunk " + type);
    png.chunks.push_back(type);
    const std::uint8_t* data = f.data() + pos + 8;
    if (type == "IHDR") {
      if (len != 13) throw std::runtime_error("png: IHDR length");
      png.width = static_cast<int>(u32(pos + 8));
      png.height = static_cast<int>(u32(pos + 12));
      if (data[8] != 8 || data[9] != 2 || data[10] != 0 || data[11] != 0 || data[12] != 0)
        throw std::runtime_error("png: only 8-bit RGB, non-interlaced is supported");
    } else if (type == "IDAT") {
      idat.insert(idat.end(), data, data + len);
    }
    pos += 12 + len;
    if (type == "IEND") break;
  }
  if (png.chunks.empty() || png.chunks.front() != "IHDR" || png.chunks.back() != "IEND")
    throw std::runtime_error("png: IHDR first and IEND last required");
  if (pos != f.size()) throw std::runtime_error("png: bytes after IEND");

  const std::vector<std::uint8_t> raw = zlibDecompress(idat);
  const std::size_t stride = static_cast<std::size_t>(png.width) * 3;
  if (raw.size() != (stride + 1) * png.height)
    throw std::runtime_error("png: decompressed size " + std::to_string(raw.size()) +
                             " does not match the image size");
  png.rgb.assign(stride * png.height, 0);
  for (int y = 0; y < png.height; ++y) {
    const std::uint8_t filter = raw[(stride + 1) * y];
    const std::uint8_t* src = &raw[(stride + 1) * y + 1];
    std::uint8_t* row = &png.rgb[stride * y];
    const std::uint8_t* up = y > 0 ? row - stride : nullptr;
    for (std::size_t i = 0; i < stride; ++i) {
      const int a = i >= 3 ? row[i - 3] : 0;
      const int b = up ? up[i] : 0;
      const int c = (up && i >= 3) ? up[i - 3] : 0;
      int pred = 0;
      switch (filter) {
        case 0: break;
        case 1: pred = a; break;
        case 2: pred = b; break;
        case 3: pred = (a + b) / 2; break;
        case 4: {
          const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
          pred = (pa <= pb && pa <= pc) ? a : (pb <= pc ? b : c);
          break;
        }
        default: throw std::runtime_error("png: bad filter type " + std::to_string(filter));
      }
      row[i] = static_cast<std::uint8_t>(src[i] + pred);
    }
  }
  return png;
}

inline std::vector<std::uint8_t> readFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

inline DecodedPng readPng(const std::string& path) { return decodePng(readFileBytes(path)); }

}  // namespace walk::plot::test
