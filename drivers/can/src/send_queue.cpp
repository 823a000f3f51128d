// The master's priority send queue (send_queue.hpp).
#include "walk/can/send_queue.hpp"

#include <stdexcept>
#include <string>

#include "walk/can/canopen.hpp"

namespace walk::can {

Priority classify(const CanFrame& f) {
  const std::uint32_t id = frameId(f);
  if (id == canopen::kNmtId) return Priority::Alarm;
  const std::uint32_t fc = canopen::functionCode(id);
  if (id == canopen::kSyncId) return Priority::Cyclic;
  if (fc == canopen::kEmcyBase) return Priority::Alarm;  // 0x081..0x0FF
  if (fc == canopen::kSdoRxBase || fc == canopen::kSdoTxBase) return Priority::Bulk;
  if (fc == canopen::kHeartbeatBase) return Priority::Alarm;
  return Priority::Cyclic;
}

SendQueue::SendQueue(int capacity_per_class) {
  if (capacity_per_class < 1) throw std::invalid_argument("SendQueue: capacity " + std::to_string(capacity_per_class) + " must be >= 1");
  for (Ring& r : ring_) r.buf.resize(static_cast<std::size_t>(capacity_per_class));
}

bool SendQueue::push(const CanFrame& f, Priority p) {
  Ring& r = ring_[static_cast<int>(p)];
  const int cap = static_cast<int>(r.buf.size());
  if (r.count == cap) {
    ++overflows_;
    return false;
  }
  r.buf[static_cast<std::size_t>((r.head + r.count) % cap)] = f;
  ++r.count;
  return true;
}

bool SendQueue::pushFront(const CanFrame& f, Priority p) {
  Ring& r = ring_[static_cast<int>(p)];
  const int cap = static_cast<int>(r.buf.size());
  if (r.count == cap) {
    ++overflows_;
    return false;
  }
  r.head = (r.head + cap - 1) % cap;
  r.buf[static_cast<std::size_t>(r.head)] = f;
  ++r.count;
  return true;
}

bool SendQueue::pop(CanFrame& f, Priority& p, bool allow_bulk) {
  for (int k = 0; k < kNumPriorities; ++k) {
    if (k == static_cast<int>(Priority::Bulk) && !allow_bulk) break;
    Ring& r = ring_[k];
    if (r.count == 0) continue;
    f = r.buf[static_cast<std::size_t>(r.head)];
    r.head = (r.head + 1) % static_cast<int>(r.buf.size());
    --r.count;
    p = static_cast<Priority>(k);
    return true;
  }
  return false;
}

int SendQueue::size() const { return ring_[0].count + ring_[1].count + ring_[2].count; }

}  // namespace walk::can
