// Identifier-order arbitration and bus-time accounting of one CAN bus (bus_arbiter.hpp).
#include "walk/can/bus_arbiter.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>
#include <string>

namespace walk::can {

BusArbiter::BusArbiter(double bitrate_bps, int n_ports) : bitrate_bps_(bitrate_bps), fifo_(static_cast<std::size_t>(std::max(0, n_ports))) {
  if (!(bitrate_bps > 0)) throw std::invalid_argument("BusArbiter: bitrate " + std::to_string(bitrate_bps) + " bit/s must be > 0");
}

int BusArbiter::addPort() {
  fifo_.emplace_back();
  return numPorts() - 1;
}

void BusArbiter::enqueue(int port, const CanFrame& f, double t_s) {
  if (port < 0 || port >= numPorts()) throw std::out_of_range("BusArbiter: port " + std::to_string(port) + " of " + std::to_string(numPorts()));
  fifo_[static_cast<std::size_t>(port)].push_back({f, t_s});
}

bool BusArbiter::empty() const {
  for (const auto& q : fifo_)
    if (!q.empty()) return false;
  return true;
}

double BusArbiter::nextStart_s() const {
  double earliest = std::numeric_limits<double>::infinity();
  for (const auto& q : fifo_)
    if (!q.empty()) earliest = std::min(earliest, q.front().t_s);
  return std::max(bus_free_s_, earliest);
}

bool BusArbiter::transmit(Transmission& out) {
  if (empty()) return false;
  const double start = nextStart_s();
  int winner = -1;
  std::uint32_t best = 0;
  for (int p = 0; p < numPorts(); ++p) {
    const auto& q = fifo_[static_cast<std::size_t>(p)];
    if (q.empty() || q.front().t_s > start) continue;
    // Arbitration compares the identifier bits MSB first; an 11-bit identifier is aligned with the
    // top 11 bits of a 29-bit one, the lower value wins.
    const CanFrame& f = q.front().frame;
    const std::uint32_t key = (f.can_id & CAN_EFF_FLAG) ? (f.can_id & CAN_EFF_MASK) : ((f.can_id & CAN_SFF_MASK) << 18);
    if (winner < 0 || key < best) {
      winner = p;
      best = key;
    }
  }
  auto& q = fifo_[static_cast<std::size_t>(winner)];
  out.port = winner;
  out.frame = q.front().frame;
  out.queued_s = q.front().t_s;
  out.start_s = start;
  out.bits = frameBits(out.frame);
  out.end_s = start + out.bits / bitrate_bps_;
  q.pop_front();
  bus_free_s_ = out.end_s;
  busy_s_ += out.end_s - out.start_s;
  ++frames_;
  bits_ += static_cast<std::uint64_t>(out.bits);
  return true;
}

}  // namespace walk::can
