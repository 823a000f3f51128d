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

struct BitStream {
  std::array<std::uint8_t, 160> bit{};
  int n = 0;
  void push(std::uint32_t value, int width) {
    for (int i = width - 1; i >= 0; --i) bit[static_cast<std::size_t>(n++)] = static_cast<std::uint8_t>((value >> i) & 1u);
  }
};

bool isExtended(const CanFrame& f) { return (f.can_id & CAN_EFF_FLAG) != 0; }
bool isRemote(const CanFrame& f) { return (f.can_id & CAN_RTR_FLAG) != 0; }
int dataBytes(const CanFrame& f) { return isRemote(f) ? 0 : (f.len > 8 ? 8 : f.len); }

// SOF .. end of CRC: the stuffed part of the frame.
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
  std::uint32_t crc = 0;
  for (int i = 0; i < s.n; ++i) {
    const std::uint32_t next = s.bit[static_cast<std::size_t>(i)] ^ ((crc >> 14) & 1u);
    crc = (crc << 1) & 0x7FFFu;
    if (next) crc ^= 0x4599u;
  }
  s.push(crc, 15);
  return s;
}

}  // namespace

int unstuffedFrameBits(const CanFrame& f) { return (isExtended(f) ? 67 : 47) + 8 * dataBytes(f); }

int stuffBits(const CanFrame& f) {
  const BitStream s = stuffedRegion(f);
  int stuffed = 0, run = 0;
  std::uint8_t last = 2;
  for (int i = 0; i < s.n; ++i) {
    const std::uint8_t b = s.bit[static_cast<std::size_t>(i)];
    if (b == last) {
      ++run;
    } else {
      last = b;
      run = 1;
    }
    if (run == 5) {  // insert the complement; it starts the next run
      ++stuffed;
      last = static_cast<std::uint8_t>(1 - b);
      run = 1;
    }
  }
  return stuffed;
}

int frameBits(const CanFrame& f) { return unstuffedFrameBits(f) + stuffBits(f); }

int worstCaseFrameBits(int data_bytes, bool extended) {
  if (data_bytes < 0 || data_bytes > 8) throw std::invalid_argument("worstCaseFrameBits: data_bytes " + std::to_string(data_bytes) + " outside 0..8");
  const int stuffed_region = (extended ? 54 : 34) + 8 * data_bytes;
  return (extended ? 67 : 47) + 8 * data_bytes + (stuffed_region - 1) / 4;
}

}  // namespace walk::can
