// Frame construction and the exact bit count of a classic CAN frame (ISO 11898-1 bit stream:
// SOF, arbitration, control, data, CRC-15 with polynomial 0x4599, then bit stuffing).
#include "walk/can/frame.hpp"

#include <array>
#include <cstring>
#include <stdexcept>
#include <string>

namespace walk::can {

CanFrame makeFrame(std::uint32_t id, const std::uint8_t* data, int len) {
  if (id > CAN_SFF_MASK) throw std::invalid_argument("CAN frame: identifier 0x" + std::to_string(id) + " above 0x7FF");
  if (len < 0 || len > CAN_MAX_DLEN) throw std::invalid_argument("CAN frame: length " + std::to_string(len) + " outside 0..8");
  CanFrame f;
  std::memset(&f, 0, sizeof f);
  f.can_id = id;
  f.len = static_cast<std::uint8_t>(len);
  if (len > 0) std::memcpy(f.data, data, static_cast<std::size_t>(len));
  return f;
}

CanFrame makeFrame(std::uint32_t id, std::initializer_list<std::uint8_t> data) {
  std::array<std::uint8_t, 8> b{};
  int n = 0;
  for (std::uint8_t v : data) {
    if (n == 8) throw std::invalid_argument("CAN frame: more than 8 data bytes");
    b[static_cast<std::size_t>(n++)] = v;
  }
  return makeFrame(id, b.data(), n);
}

namespace {

bool isExtended(const CanFrame& f) { return (f.can_id & CAN_EFF_FLAG) != 0; }
bool isRemote(const CanFrame& f) { return (f.can_id & CAN_RTR_FLAG) != 0; }
int dataBytes(const CanFrame& f) { return isRemote(f) ? 0 : (f.len > 8 ? 8 : f.len); }

// SOF .. end of CRC, the stuffed part of the frame, as bits (first bit most significant; at most
// 118 bits: extended, 8 bytes).
__extension__ typedef unsigned __int128 Bits128;  // GCC / Clang; __extension__: no -Wpedantic warning
struct BitStream {
  Bits128 bits = 0;
  int n = 0;
  void push(std::uint32_t value, int width) {
    bits = (bits << width) | (value & ((width == 32 ? 0u : (1u << width)) - 1u));
    n += width;
  }
  unsigned bitAt(int i) const { return static_cast<unsigned>((bits >> (n - 1 - i)) & 1u); }
  unsigned byteAt(int i) const { return static_cast<unsigned>((bits >> (n - 8 - i)) & 0xFFu); }  // bits i..i+7
};

// CRC-15 (polynomial 0x4599) over 8 bits at once: crc' = (crc << 8) ^ T[(crc >> 7) ^ byte].
const std::array<std::uint16_t, 256>& crcTable() {
  static const std::array<std::uint16_t, 256> t = [] {
    std::array<std::uint16_t, 256> out{};
    for (unsigned i = 0; i < 256; ++i) {
      unsigned c = i << 7;
      for (int k = 0; k < 8; ++k) c = (c & 0x4000u) ? ((c << 1) ^ 0x4599u) : (c << 1);
      out[i] = static_cast<std::uint16_t>(c & 0x7FFFu);
    }
    return out;
  }();
  return t;
}

// Bit stuffing over 8 bits at once. State: last bit and length of its run (1..4) = last * 4 + run - 1.
struct StuffStep {
  std::uint8_t stuffed, state;
};
StuffStep stuffBit(std::uint8_t state, unsigned b, int& stuffed) {
  unsigned last = state >> 2, run = (state & 3u) + 1;
  if (b == last) {
    ++run;
  } else {
    last = b;
    run = 1;
  }
  if (run == 5) {  // insert the complement; it starts the next run
    ++stuffed;
    last = 1 - b;
    run = 1;
  }
  return {0, static_cast<std::uint8_t>(last * 4 + run - 1)};
}
const std::array<std::array<StuffStep, 256>, 8>& stuffTable() {
  static const std::array<std::array<StuffStep, 256>, 8> t = [] {
    std::array<std::array<StuffStep, 256>, 8> out{};
    for (unsigned s = 0; s < 8; ++s)
      for (unsigned x = 0; x < 256; ++x) {
        int stuffed = 0;
        std::uint8_t state = static_cast<std::uint8_t>(s);
        for (int k = 7; k >= 0; --k) state = stuffBit(state, (x >> k) & 1u, stuffed).state;
        out[s][x] = {static_cast<std::uint8_t>(stuffed), state};
      }
    return out;
  }();
  return t;
}

BitStream stuffedRegion(const CanFrame& f) {
  BitStream s;
  const int n = dataBytes(f);
  s.push(0, 1);  // SOF
  if (isExtended(f)) {
    const std::uint32_t id = f.can_id & CAN_EFF_MASK;
    s.push(id >> 18, 11);
    s.push(1, 1);  // SRR
    s.push(1, 1);  // IDE
    s.push(id & 0x3FFFFu, 18);
    s.push(isRemote(f) ? 1 : 0, 1);
    s.push(0, 2);  // r1, r0
  } else {
    s.push(f.can_id & CAN_SFF_MASK, 11);
    s.push(isRemote(f) ? 1 : 0, 1);
    s.push(0, 1);  // IDE
    s.push(0, 1);  // r0
  }
  s.push(f.len > 8 ? 8u : f.len, 4);
  for (int i = 0; i < n; ++i) s.push(f.data[i], 8);
  // CRC-15 of SOF .. data: the leading bits one at a time, then whole bytes from the table.
  std::uint32_t crc = 0;
  const int lead = s.n % 8;
  for (int i = 0; i < lead; ++i) {
    const std::uint32_t next = s.bitAt(i) ^ ((crc >> 14) & 1u);
    crc = (crc << 1) & 0x7FFFu;
    if (next) crc ^= 0x4599u;
  }
  const auto& T = crcTable();
  for (int i = lead; i < s.n; i += 8) crc = ((crc << 8) ^ T[((crc >> 7) ^ s.byteAt(i)) & 0xFFu]) & 0x7FFFu;
  s.push(crc, 15);
  return s;
}

}  // namespace

int unstuffedFrameBits(const CanFrame& f) { return (isExtended(f) ? 67 : 47) + 8 * dataBytes(f); }

int stuffBits(const CanFrame& f) {
  const BitStream s = stuffedRegion(f);
  // The SOF (0) starts a run of 1; then 8 bits at a time from the table, the rest one at a time.
  int stuffed = 0;
  std::uint8_t state = 0;
  int i = 1;
  const auto& T = stuffTable();
  for (; i + 8 <= s.n; i += 8) {
    const StuffStep st = T[state][s.byteAt(i)];
    stuffed += st.stuffed;
    state = st.state;
  }
  for (; i < s.n; ++i) state = stuffBit(state, s.bitAt(i), stuffed).state;
  return stuffed;
}

int frameBits(const CanFrame& f) { return unstuffedFrameBits(f) + stuffBits(f); }

int worstCaseFrameBits(int data_bytes, bool extended) {
  if (data_bytes < 0 || data_bytes > 8) throw std::invalid_argument("worstCaseFrameBits: data_bytes " + std::to_string(data_bytes) + " outside 0..8");
  const int stuffed_region = (extended ? 54 : 34) + 8 * data_bytes;
  return (extended ? 67 : 47) + 8 * data_bytes + (stuffed_region - 1) / 4;
}

}  // namespace walk::can
