#pragma once
// Classic CAN frames (struct can_frame of <linux/can.h>, 16 bytes) and their bit time on the wire.
//
// A base-format (11-bit identifier) data frame is 47 + 8 n bits before stuffing (n data bytes):
// SOF, identifier, RTR, IDE, r0, DLC, data, CRC-15 (the 34 + 8 n bits that are stuffed) plus CRC
// delimiter, ACK slot and delimiter, EOF and the 3-bit intermission. The transmitter inserts a
// complementary stuff bit after 5 equal bits, at most floor((34 + 8 n - 1) / 4) of them:
// 111..135 bits for 8 data bytes, 47..55 bits for a SYNC (0 bytes). Extended (29-bit) frames:
// 67 + 8 n bits and up to floor((54 + 8 n - 1) / 4) stuff bits.
#include <cstdint>
#include <initializer_list>

#include <linux/can.h>

namespace walk::can {

using CanFrame = struct can_frame;
static_assert(sizeof(CanFrame) == 16, "struct can_frame is 16 bytes");

// An 11-bit data frame with `len` bytes from `data`. Throws std::invalid_argument for an identifier
// above 0x7FF or len > 8.
CanFrame makeFrame(std::uint32_t id, const std::uint8_t* data, int len);
CanFrame makeFrame(std::uint32_t id, std::initializer_list<std::uint8_t> data);

inline std::uint32_t frameId(const CanFrame& f) {
  return (f.can_id & CAN_EFF_FLAG) ? (f.can_id & CAN_EFF_MASK) : (f.can_id & CAN_SFF_MASK);
}

// Bits of the frame before stuffing: 47 + 8 n (base), 67 + 8 n (extended); remote frames carry no data.
int unstuffedFrameBits(const CanFrame& f);
// The exact bit count on the wire of this frame: its bit stream (with the CRC-15 computed) stuffed.
int frameBits(const CanFrame& f);
// Upper bound for any frame with `data_bytes` bytes (the bus-load budget): 47 + 8 n + floor((33 + 8 n) / 4).
int worstCaseFrameBits(int data_bytes, bool extended = false);
// Stuff bits the transmitter inserts in this frame.
int stuffBits(const CanFrame& f);

inline double bitsToSeconds(int bits, double bitrate_bps) { return bits / bitrate_bps; }

}  // namespace walk::can
