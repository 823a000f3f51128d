#pragma once
// The CAN transport: how the master (and the emulator) put `struct can_frame`s on a bus and take
// them off. Two implementations: SocketCanTransport (kernel CAN, socketcan_transport.hpp) and
// UserSpaceTransport (a UNIX SEQPACKET client of a BusHub, user_space_bus.hpp); transport_probe.hpp
// picks one at run time. All calls are non-blocking except waitReadable().
#include <cstdint>
#include <string>
#include <vector>

#include "walk/can/frame.hpp"

namespace walk::can {

enum class SendResult { Sent, QueueFull, BusOff, Error };
enum class BusState { ErrorActive, ErrorWarning, ErrorPassive, BusOff };
const char* busStateName(BusState s);

// Receive filter with CAN_RAW_FILTER semantics: a frame passes when (id & mask) == (filter.id & mask).
struct CanFilter {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
};

struct TransportStats {
  std::uint64_t sent = 0, received = 0;
  std::uint64_t queue_full = 0;     // ENOBUFS / EAGAIN on send
  std::uint64_t error_frames = 0;   // SocketCAN error frames seen
  std::uint64_t bus_off_events = 0;
  std::uint64_t filtered_out = 0;
};

class CanTransport {
 public:
  virtual ~CanTransport() = default;
  virtual const std::string& name() const = 0;
  virtual const char* kind() const = 0;  // "socketcan" | "userspace"
  // Hands one frame to the controller / hub. QueueFull: try again later (the caller keeps it).
  virtual SendResult send(const CanFrame& f) = 0;
  // One received data frame with its receive timestamp (CLOCK_REALTIME seconds, SO_TIMESTAMP);
  // false when nothing is pending. Error frames and filtered frames are consumed, not returned.
  virtual bool receive(CanFrame& f, double& t_s) = 0;
  // Several frames in one call where the transport can (sendmmsg / recvmmsg); the defaults loop.
  // sendBatch returns how many were handed over (the rest: try again later); receiveBatch how
  // many were read (at most max).
  virtual int sendBatch(const CanFrame* frames, int n);
  virtual int receiveBatch(CanFrame* frames, double* t_s, int max);
  // Waits until a frame may be read or timeout_s passes; true when readable.
  virtual bool waitReadable(double timeout_s) = 0;
  virtual int fd() const = 0;
  virtual void setFilters(const std::vector<CanFilter>& filters) = 0;
  // A transport may hold sent frames back to put several buses' frames into one packet (the
  // user-space link, hub_link.hpp): they go out at flushSends() at the latest (and before
  // waitReadable on that transport). SocketCAN and the per-bus user-space client send at once.
  virtual void flushSends() {}
  // True when received frames wait in user space (a receive returns them although the socket
  // itself may not be readable: a shared link read them for another bus, or a packet was larger
  // than the caller's buffer).
  virtual bool rxPending() const { return false; }
  // True when the controller has no frame of ours pending (bulk frames are handed over only then).
  virtual bool txIdle() const { return true; }
  virtual BusState busState() const { return BusState::ErrorActive; }
  const TransportStats& stats() const { return stats_; }

 protected:
  TransportStats stats_;
};

}  // namespace walk::can
