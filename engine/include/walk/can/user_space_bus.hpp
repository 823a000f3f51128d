#pragma once
// A CAN bus in user space, for machines without kernel CAN: a hub process (or thread) listens on
// a UNIX SOCK_SEQPACKET socket; every client (the master, the emulator, a logger) sends and
// receives raw 16-byte `struct can_frame`s as on a SocketCAN raw socket. A packet carries 1 to
// kFramesPerPacket frames back to back (k x 16 bytes, in order): a batch (one cycle's RPDOs + SYNC,
// a bus's TPDOs) costs one packet instead of one per frame, on the way in and out of the hub. A
// client that sends one frame per packet is still understood.
// The hub is the wire: frames waiting from several clients are arbitrated by identifier
// (BusArbiter: each client is one controller with a FIFO), every frame is delivered to all other
// clients, and the bus time of each frame (its exact bit count at the bit rate) is accounted.
//
// A UNIX datagram-style socket queues at most net.unix.max_dgram_qlen (10) packets for its reader:
// the hub keeps what a client's socket refuses in a backlog (in order) and sends it when the socket
// is writable again, and UserSpaceTransport::send waits briefly for room, so no frame is lost.
//
// Addresses: "@name" is a Linux abstract socket (no file, gone with the process); anything else is
// a filesystem path (created by the hub, unlinked when it closes). uniqueAddress() gives a fresh
// abstract name per call (per-test buses).
#include <atomic>
#include <deque>
#include <cstdint>
#include <mutex>
#include <poll.h>
#include <stop_token>
#include <string>
#include <vector>

#include "walk/can/bus_arbiter.hpp"
#include "walk/can/candump_log.hpp"
#include "walk/can/transport.hpp"

namespace walk::can {

// Frames per packet of the user-space bus at most (1 KiB).
inline constexpr int kFramesPerPacket = 64;

struct HubStats {
  std::uint64_t frames = 0;
  std::uint64_t bits = 0;
  double busy_s = 0.0;          // bus time of all frames
  double elapsed_s = 0.0;       // since the hub started
  double max_wait_s = 0.0;      // longest time a frame waited for the wire (arbitration + queue)
  std::uint64_t dropped = 0;    // deliveries given up (a client that takes nothing: backlog over 65536 frames)
  std::uint64_t deferred = 0;   // deliveries that waited in the hub because the client's socket was full
  int clients = 0;
};

class BusHub {
 public:
  explicit BusHub(const std::string& address, double bitrate_bps = 1e6);
  ~BusHub();
  BusHub(const BusHub&) = delete;
  BusHub& operator=(const BusHub&) = delete;

  const std::string& address() const { return address_; }
  // Log every frame as it goes on the wire (timestamps: CLOCK_REALTIME), interface name `iface`.
  void setLog(CandumpWriter* log, const std::string& iface);
  // One round: accept clients, read what they sent, arbitrate and deliver. Returns frames delivered.
  int pollOnce(double timeout_s);
  // pollOnce until stop is requested.
  void run(std::stop_token stop);
  HubStats stats() const;

  static std::string uniqueAddress(const std::string& tag);

 private:
  struct Client {
    int fd;
    int port;
    std::vector<CanFrame> out;     // frames for it, sent with sendmmsg; what its socket did not take yet stays
    std::size_t out_head = 0;
  };
  void deliver(Client& c, const CanFrame& f);
  void drainBacklog(Client& c);
  void acceptClients();
  void removeClient(std::size_t k);
  void readClient(std::size_t k, short revents, double now_s);

  std::string address_;
  int listen_fd_ = -1;
  std::vector<Client> clients_;
  BusArbiter arbiter_;
  double t0_s_ = 0.0;
  CandumpWriter* log_ = nullptr;
  std::string log_iface_;
  std::vector<CanFrame> rx_scratch_;  // kRxPackets x kFramesPerPacket, sized once
  std::vector<pollfd> fds_;
  mutable std::mutex stats_mutex_;
  HubStats stats_;
};

// A client of a BusHub.
class UserSpaceTransport final : public CanTransport {
 public:
  // Connects to the hub at `address`; throws std::system_error naming it. `name` names the bus in
  // logs (default: the address).
  explicit UserSpaceTransport(const std::string& address, const std::string& name = "");
  ~UserSpaceTransport() override;
  UserSpaceTransport(const UserSpaceTransport&) = delete;
  UserSpaceTransport& operator=(const UserSpaceTransport&) = delete;

  const std::string& name() const override { return name_; }
  const char* kind() const override { return "userspace"; }
  SendResult send(const CanFrame& f) override;
  bool receive(CanFrame& f, double& t_s) override;
  int sendBatch(const CanFrame* frames, int n) override;
  int receiveBatch(CanFrame* frames, double* t_s, int max) override;
  bool waitReadable(double timeout_s) override;
  int fd() const override { return fd_; }
  void setFilters(const std::vector<CanFilter>& filters) override { filters_ = filters; }
  bool connected() const { return fd_ >= 0; }

 private:
  // Keeps frames of a packet that did not fit the caller's buffer (returned first next time).
  void keep(const CanFrame& f, double t_s);

  std::string name_;
  int fd_ = -1;
  std::vector<CanFilter> filters_;
  std::vector<CanFrame> rx_scratch_;          // kRxPackets x kFramesPerPacket, sized once
  std::vector<CanFrame> pending_;             // capacity kRxPackets x kFramesPerPacket
  std::vector<double> pending_t_;
  std::size_t pending_head_ = 0;
};

}  // namespace walk::can
