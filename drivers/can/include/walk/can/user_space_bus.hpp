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
// One hub may carry several buses (one thread for all): per-bus clients connect to their bus's
// address; a link client (HubLink, hub_link.hpp) connects to the hub's link address and carries
// the frames of every bus in one connection (one packet per direction and control cycle).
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
#include "walk/can/hub_link.hpp"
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
  std::uint64_t deferred = 0;   // times a client's socket was full and frames waited in the hub (whole hub)
  std::uint64_t malformed = 0;  // link packets with a bad segment (whole hub; the rest of the packet is dropped)
  int clients = 0;              // per-bus clients of this bus + link clients
};

// One bus of a hub: its clients' address, bit rate and name (the candump interface name).
struct HubBusSpec {
  std::string address;
  double bitrate_bps = 1e6;
  std::string name;
};

class BusHub {
 public:
  // A hub of one bus (no link address).
  explicit BusHub(const std::string& address, double bitrate_bps = 1e6);
  // A hub of several buses, served by one thread: a per-bus client connects to its bus's address
  // and exchanges plain frames; a link client (hub_link.hpp) connects to `link_address` ("" =
  // none) and exchanges the frames of every bus in one connection. Each bus is its own wire
  // (arbiter, bus time, log) whoever its clients are.
  BusHub(const std::vector<HubBusSpec>& buses, const std::string& link_address);
  ~BusHub();
  BusHub(const BusHub&) = delete;
  BusHub& operator=(const BusHub&) = delete;

  int numBuses() const { return static_cast<int>(buses_.size()); }
  const std::string& address(int bus = 0) const { return buses_[static_cast<std::size_t>(bus)].address; }
  const std::string& linkAddress() const { return link_address_; }
  // Log every frame of the bus as it goes on the wire (timestamps: CLOCK_REALTIME), interface name `iface`.
  void setLog(CandumpWriter* log, const std::string& iface) { setLog(0, log, iface); }
  void setLog(int bus, CandumpWriter* log, const std::string& iface);
  // One round: accept clients, read what they sent, arbitrate and deliver. Returns frames delivered.
  int pollOnce(double timeout_s);
  // pollOnce until stop is requested.
  void run(std::stop_token stop);
  HubStats stats(int bus = 0) const;

  static std::string uniqueAddress(const std::string& tag);

 private:
  struct Client {
    int fd;
    int bus;                       // its bus; -1: a link client (on every bus)
    std::vector<int> ports;        // arbiter port per bus (-1: not on that bus)
    std::vector<CanFrame> out;     // for it: plain frames, or link records; what its socket did not take yet stays
    std::size_t out_head = 0;
    int open_segment = -1;         // link: the segment header deliveries extend
  };
  struct Bus {
    std::string address;
    int listen_fd = -1;
    BusArbiter arbiter{1e6, 0};
    CandumpWriter* log = nullptr;
    std::string log_iface;
    HubStats stats;
  };
  void open(const std::vector<HubBusSpec>& buses, const std::string& link_address);
  int listenOn(const std::string& address);
  void deliver(Client& c, int bus, const CanFrame& f);
  void drainBacklog(Client& c);
  void acceptClients(int listen_fd, int bus);
  void removeClient(std::size_t k);
  void readClient(std::size_t k, short revents, double now_s);

  std::vector<Bus> buses_;
  std::string link_address_;
  int link_listen_fd_ = -1;
  std::vector<Client> clients_;
  double t0_s_ = 0.0;
  std::vector<CanFrame> rx_scratch_;  // kRxPackets x kLinkPacketRecords, sized once
  std::vector<pollfd> fds_;
  int n_listen_ = 0;
  mutable std::mutex stats_mutex_;
  std::uint64_t deferred_ = 0, malformed_ = 0;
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
  bool rxPending() const override { return pending_head_ < pending_.size(); }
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
