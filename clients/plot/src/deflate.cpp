// zlib stream (RFC 1950) with one deflate block (RFC 1951, BTYPE = 01: fixed Huffman codes).
// LZ77 matching: 3-byte hash, chains over a 32 KiB window, greedy longest match.
#include <array>
#include <vector>

#include "walk/plot/png_encoder.hpp"

namespace walk::plot {
namespace {

constexpr int kWindow = 32768;
constexpr int kWindowMask = kWindow - 1;
constexpr int kMinMatch = 3;
constexpr int kMaxMatch = 258;
constexpr int kHashBits = 15;
constexpr int kHashSize = 1 << kHashBits;
constexpr int kMaxChain = 8;  // candidates examined per position
constexpr int kGoodEnough = 64;  // stop searching once a match this long is found
constexpr int kMaxInsert = 16;   // inner positions of longer matches are not hashed (as zlib)

// RFC 1951 3.2.5: length codes 257..285 and distance codes 0..29.
constexpr std::array<int, 29> kLengthBase = {3,  4,  5,  6,  7,  8,  9,  10, 11,  13,
                                             15, 17, 19, 23, 27, 31, 35, 43, 51,  59,
                                             67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr std::array<int, 29> kLengthExtra = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                              2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr std::array<int, 30> kDistBase = {1,    2,    3,    4,    5,    7,     9,     13,
                                           17,   25,   33,   49,   65,   97,    129,   193,
                                           257,  385,  513,  769,  1025, 1537,  2049,  3073,
                                           4097, 6145, 8193, 12289, 16385, 24577};
constexpr std::array<int, 30> kDistExtra = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                            6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};

// LSB-first bit packer; Huffman codes are passed bit-reversed (deflate sends them MSB first).
class BitWriter {
 public:
  explicit BitWriter(std::vector<std::uint8_t>& out) : out_(out) {}
  void put(std::uint32_t bits, int count) {
    acc_ |= static_cast<std::uint64_t>(bits) << fill_;
    fill_ += count;
    while (fill_ >= 8) {
      out_.push_back(static_cast<std::uint8_t>(acc_ & 0xFFu));
      acc_ >>= 8;
      fill_ -= 8;
    }
  }
  void flush() {
    if (fill_ > 0) out_.push_back(static_cast<std::uint8_t>(acc_ & 0xFFu));
    acc_ = 0;
    fill_ = 0;
  }

 private:
  std::vector<std::uint8_t>& out_;
  std::uint64_t acc_ = 0;
  int fill_ = 0;
};

constexpr std::uint32_t reverseBits(std::uint32_t code, int length) {
  std::uint32_t r = 0;
  for (int i = 0; i < length; ++i) r |= ((code >> i) & 1u) << (length - 1 - i);
  return r;
}

struct Code {
  std::uint16_t bits = 0;  // already reversed
  std::uint8_t length = 0;
};

// RFC 1951 3.2.6: the fixed literal/length code.
constexpr std::array<Code, 288> makeFixedLitLen() {
  std::array<Code, 288> codes{};
  for (int s = 0; s < 288; ++s) {
    std::uint32_t code = 0;
    int len = 0;
    if (s < 144) { code = 0x30 + s; len = 8; }
    else if (s < 256) { code = 0x190 + (s - 144); len = 9; }
    else if (s < 280) { code = s - 256; len = 7; }
    else { code = 0xC0 + (s - 280); len = 8; }
    codes[s] = {static_cast<std::uint16_t>(reverseBits(code, len)), static_cast<std::uint8_t>(len)};
  }
  return codes;
}

constexpr auto kFixedLitLen = makeFixedLitLen();

constexpr std::array<std::uint8_t, kMaxMatch + 1> makeLengthCodeIndex() {
  std::array<std::uint8_t, kMaxMatch + 1> index{};
  for (int i = 0; i < 29; ++i) {
    const int end = (i + 1 < 29) ? kLengthBase[i + 1] : kMaxMatch + 1;
    for (int len = kLengthBase[i]; len < end && len <= kMaxMatch; ++len)
      index[len] = static_cast<std::uint8_t>(i);
  }
  index[kMaxMatch] = 28;  // 258 has its own code (285), not 284 + 31
  return index;
}

constexpr auto kLengthCodeIndex = makeLengthCodeIndex();

int distanceCodeIndex(int dist) {
  int lo = 0, hi = 29;  // largest i with kDistBase[i] <= dist
  while (lo < hi) {
    const int mid = (lo + hi + 1) / 2;
    if (kDistBase[mid] <= dist) lo = mid; else hi = mid - 1;
  }
  return lo;
}

void putLiteral(BitWriter& w, int symbol) {
  const Code c = kFixedLitLen[symbol];
  w.put(c.bits, c.length);
}

void putMatch(BitWriter& w, int length, int dist) {
  const int li = kLengthCodeIndex[length];
  putLiteral(w, 257 + li);
  if (kLengthExtra[li] > 0)
    w.put(static_cast<std::uint32_t>(length - kLengthBase[li]), kLengthExtra[li]);
  const int di = distanceCodeIndex(dist);
  w.put(reverseBits(static_cast<std::uint32_t>(di), 5), 5);  // fixed distance codes: 5 bits
  if (kDistExtra[di] > 0) w.put(static_cast<std::uint32_t>(dist - kDistBase[di]), kDistExtra[di]);
}

inline std::uint32_t hash3(const std::uint8_t* p) {
  const std::uint32_t v = (static_cast<std::uint32_t>(p[0]) << 16) |
                          (static_cast<std::uint32_t>(p[1]) << 8) | p[2];
  return (v * 2654435761u) >> (32 - kHashBits);
}

}  // namespace

std::vector<std::uint8_t> zlibCompress(std::span<const std::uint8_t> data) {
  std::vector<std::uint8_t> out;
  out.reserve(data.size() / 8 + 64);
  out.push_back(0x78);  // CMF: deflate, 32 KiB window
  out.push_back(0x01);  // FLG: (0x78 * 256 + 0x01) % 31 == 0, no dictionary
  BitWriter w(out);
  w.put(1, 1);  // BFINAL
  w.put(1, 2);  // BTYPE = 01, fixed Huffman

  const std::uint8_t* src = data.data();
  const int n = static_cast<int>(data.size());
  std::vector<int> head(kHashSize, -1);
  std::vector<int> prev(kWindow, -1);
  auto insert = [&](int pos) {
    const std::uint32_t h = hash3(src + pos);
    prev[pos & kWindowMask] = head[h];
    head[h] = pos;
  };

  int i = 0;
  while (i < n) {
    int best_len = 0, best_dist = 0;
    if (i + kMinMatch <= n) {
      const int max_len = std::min(kMaxMatch, n - i);
      int cand = head[hash3(src + i)];
      for (int chain = 0; cand >= 0 && chain < kMaxChain; ++chain) {
        const int dist = i - cand;
        if (dist > kWindow - 1) break;  // keep the chain inside the window (prev[] wraps)
        if (src[cand + best_len] == src[i + best_len]) {
          int len = 0;
          while (len < max_len && src[cand + len] == src[i + len]) ++len;
          if (len > best_len) {
            best_len = len;
            best_dist = dist;
            if (len >= kGoodEnough || len == max_len) break;
          }
        }
        const int next = prev[cand & kWindowMask];
        if (next >= cand) break;  // slot was overwritten by a newer position
        cand = next;
      }
    }
    if (best_len >= kMinMatch) {
      putMatch(w, best_len, best_dist);
      const int end = i + best_len;
      if (best_len <= kMaxInsert) {
        for (; i < end; ++i)
          if (i + kMinMatch <= n) insert(i);
      } else {  // the match start and its last positions (keeps short distances in runs)
        insert(i);
        for (i = end - kMinMatch; i < end; ++i)
          if (i + kMinMatch <= n) insert(i);
      }
    } else {
      putLiteral(w, src[i]);
      if (i + kMinMatch <= n) insert(i);
      ++i;
    }
  }
  putLiteral(w, 256);  // end of block
  w.flush();
  const std::uint32_t a = adler32(data);
  out.push_back(static_cast<std::uint8_t>(a >> 24));
  out.push_back(static_cast<std::uint8_t>(a >> 16));
  out.push_back(static_cast<std::uint8_t>(a >> 8));
  out.push_back(static_cast<std::uint8_t>(a));
  return out;
}

}  // namespace walk::plot
