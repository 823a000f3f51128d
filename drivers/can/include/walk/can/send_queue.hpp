#pragma once
// The master's send queue with priorities after RTNET (chapter 6: alarm > condition > message >
// mail > file; an alarm is never jammed behind a file transfer). Three classes here:
//   Alarm  - NMT, EMCY-class and anything safety related;
//   Cyclic - SYNC and PDOs, first in first out within the class (the RPDOs of a cycle stay ahead
//            of the SYNC that makes the nodes apply them);
//   Bulk   - SDO (configuration, "file"): handed to the controller only when its transmit FIFO is
//            empty, so a queued SYNC or alarm waits at most for the one bulk frame on the wire.
// Fixed capacity rings (no allocation after construction).
#include <cstdint>
#include <vector>

#include "walk/can/frame.hpp"

namespace walk::can {

enum class Priority : int { Alarm = 0, Cyclic = 1, Bulk = 2 };
constexpr int kNumPriorities = 3;
Priority classify(const CanFrame& f);

class SendQueue {
 public:
  explicit SendQueue(int capacity_per_class = 512);
  // False (and counted) when the class is full.
  bool push(const CanFrame& f) { return push(f, classify(f)); }
  bool push(const CanFrame& f, Priority p);
  // Puts a frame back at the head of its class (the transport refused it).
  bool pushFront(const CanFrame& f, Priority p);
  // The next frame: highest class first; Bulk only when allow_bulk.
  bool pop(CanFrame& f, Priority& p, bool allow_bulk);
  int size(Priority p) const { return ring_[static_cast<int>(p)].count; }
  int size() const;
  std::uint64_t overflows() const { return overflows_; }

 private:
  struct Ring {
    std::vector<CanFrame> buf;
    int head = 0, count = 0;
  };
  Ring ring_[kNumPriorities];
  std::uint64_t overflows_ = 0;
};

}  // namespace walk::can
