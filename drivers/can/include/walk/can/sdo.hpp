#pragma once
// Expedited SDO (CiA 301): 4-byte-or-less reads and writes of one object-dictionary entry, one
// request frame and one response frame. Command specifiers:
//   download request 0x23/0x27/0x2B/0x2F (4/3/2/1 bytes), response 0x60;
//   upload request 0x40, response 0x43/0x47/0x4B/0x4F; abort 0x80 with a 32-bit abort code.
#include <cstdint>
#include <cstring>

#include "walk/can/frame.hpp"

namespace walk::can::sdo {

enum class Kind { DownloadRequest, DownloadResponse, UploadRequest, UploadResponse, Abort, Unsupported };

struct Message {
  Kind kind = Kind::Unsupported;
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t value = 0;  // data (little endian) or abort code
  int size = 0;             // data bytes 1..4 (requests / upload responses)
};

constexpr std::uint32_t kAbortNoObject = 0x06020000;     // object does not exist
constexpr std::uint32_t kAbortNoSubindex = 0x06090011;   // sub-index does not exist
constexpr std::uint32_t kAbortValueRange = 0x06090030;   // value range exceeded
constexpr std::uint32_t kAbortReadOnly = 0x06010002;     // attempt to write a read only object
constexpr std::uint32_t kAbortTimeout = 0x05040000;      // SDO protocol timed out
constexpr std::uint32_t kAbortState = 0x08000022;        // not possible in the present device state

CanFrame downloadRequest(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int size);
CanFrame uploadRequest(int node, std::uint16_t index, std::uint8_t sub);
CanFrame downloadResponse(int node, std::uint16_t index, std::uint8_t sub);
CanFrame uploadResponse(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int size);
CanFrame abort(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t code, bool from_server);

// Decodes the 8 data bytes of an SDO frame (either direction).
Message parse(const CanFrame& f);

inline std::uint32_t floatBits(float v) { std::uint32_t u; std::memcpy(&u, &v, 4); return u; }
inline float bitsFloat(std::uint32_t u) { float v; std::memcpy(&v, &u, 4); return v; }

}  // namespace walk::can::sdo
