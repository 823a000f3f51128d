#pragma once
// The wire of one CAN bus as a discrete-event model: every port (a CAN controller) has a
// transmit FIFO; when the bus is idle, the heads of the FIFOs that are ready contend and the
// lowest identifier wins (CSMA/CR bitwise arbitration; a dominant 0 wins); the winner occupies the
// bus for its exact bit count (frame.hpp) at the bit rate, non-pre-emptively. Used by the BusHub
// (bus-time accounting of the user-space bus) and by tests of the master's priorities.
#include <cstdint>
#include <deque>
#include <vector>

#include "walk/can/frame.hpp"

namespace walk::can {

struct Transmission {
  int port = -1;
  CanFrame frame{};
  double queued_s = 0.0;  // when the frame reached its controller's FIFO
  double start_s = 0.0;   // start of frame on the wire
  double end_s = 0.0;     // end of the intermission
  int bits = 0;
};

class BusArbiter {
 public:
  BusArbiter(double bitrate_bps, int n_ports);
  int addPort();
  int numPorts() const { return static_cast<int>(fifo_.size()); }
  double bitrate() const { return bitrate_bps_; }

  void enqueue(int port, const CanFrame& f, double t_s);
  int pending(int port) const { return static_cast<int>(fifo_[static_cast<std::size_t>(port)].size()); }
  bool empty() const;
  // The time the next frame would start (max(bus free, earliest ready head)); +inf when empty.
  double nextStart_s() const;
  // Arbitrates and transmits the next frame; false when nothing is queued.
  bool transmit(Transmission& out);

  double busFree_s() const { return bus_free_s_; }
  double busy_s() const { return busy_s_; }
  std::uint64_t frames() const { return frames_; }
  std::uint64_t bits() const { return bits_; }

 private:
  struct Queued {
    CanFrame frame;
    double t_s;
  };
  double bitrate_bps_;
  std::vector<std::deque<Queued>> fifo_;
  double bus_free_s_ = 0.0;
  double busy_s_ = 0.0;
  std::uint64_t frames_ = 0, bits_ = 0;
};

}  // namespace walk::can
