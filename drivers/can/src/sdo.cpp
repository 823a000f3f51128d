// Expedited SDO frames (CiA 301 section 7.2.4.3).
#include "walk/can/sdo.hpp"

#include <stdexcept>
#include <string>

#include "walk/can/canopen.hpp"

namespace walk::can::sdo {
namespace {

CanFrame frame(std::uint32_t id, std::uint8_t cs, std::uint16_t index, std::uint8_t sub, std::uint32_t value) {
  std::uint8_t d[8] = {cs, 0, 0, sub, 0, 0, 0, 0};
  canopen::putU16(d + 1, index);
  canopen::putU32(d + 4, value);
  return makeFrame(id, d, 8);
}

void checkSize(int size) {
  if (size < 1 || size > 4) throw std::invalid_argument("expedited SDO: size " + std::to_string(size) + " outside 1..4 bytes");
}

}  // namespace

CanFrame downloadRequest(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int size) {
  checkSize(size);
  const std::uint8_t cs = static_cast<std::uint8_t>(0x23 | ((4 - size) << 2));
  const std::uint32_t mask = size == 4 ? 0xFFFFFFFFu : ((1u << (8 * size)) - 1u);
  return frame(canopen::kSdoRxBase + static_cast<std::uint32_t>(node), cs, index, sub, value & mask);
}

CanFrame uploadRequest(int node, std::uint16_t index, std::uint8_t sub) {
  return frame(canopen::kSdoRxBase + static_cast<std::uint32_t>(node), 0x40, index, sub, 0);
}

CanFrame downloadResponse(int node, std::uint16_t index, std::uint8_t sub) {
  return frame(canopen::kSdoTxBase + static_cast<std::uint32_t>(node), 0x60, index, sub, 0);
}

CanFrame uploadResponse(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int size) {
  checkSize(size);
  const std::uint8_t cs = static_cast<std::uint8_t>(0x43 | ((4 - size) << 2));
  return frame(canopen::kSdoTxBase + static_cast<std::uint32_t>(node), cs, index, sub, value);
}

CanFrame abort(int node, std::uint16_t index, std::uint8_t sub, std::uint32_t code, bool from_server) {
  const std::uint32_t base = from_server ? canopen::kSdoTxBase : canopen::kSdoRxBase;
  return frame(base + static_cast<std::uint32_t>(node), 0x80, index, sub, code);
}

Message parse(const CanFrame& f) {
  Message m;
  if (f.len < 8) return m;
  const std::uint8_t cs = f.data[0];
  m.index = canopen::getU16(f.data + 1);
  m.sub = f.data[3];
  m.value = canopen::getU32(f.data + 4);
  const bool from_server = canopen::functionCode(frameId(f)) == canopen::kSdoTxBase;
  const int size = (cs & 0x01) ? 4 - ((cs >> 2) & 0x3) : 4;
  if (cs == 0x80) {
    m.kind = Kind::Abort;
  } else if (!from_server && (cs & 0xE0) == 0x20 && (cs & 0x02)) {
    m.kind = Kind::DownloadRequest;
    m.size = size;
  } else if (!from_server && cs == 0x40) {
    m.kind = Kind::UploadRequest;
  } else if (from_server && cs == 0x60) {
    m.kind = Kind::DownloadResponse;
  } else if (from_server && (cs & 0xE0) == 0x40 && (cs & 0x02)) {
    m.kind = Kind::UploadResponse;
    m.size = size;
  }
  if (m.size > 0 && m.size < 4) m.value &= (1u << (8 * m.size)) - 1u;
  return m;
}

}  // namespace walk::can::sdo
