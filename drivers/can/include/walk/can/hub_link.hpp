#pragma once
// One connection to a BusHub for all of its buses (user_space_bus.hpp): the frames of several
// buses travel in one SOCK_SEQPACKET packet, so a control cycle of the master costs one send and
// one receive system call whatever the number of buses (per bus: one each, before).
//
// Wire format of a link packet: 16-byte records, a sequence of segments; a segment is a header
// record (can_id kLinkHeaderId, data[0..1] bus index, data[2..3] frame count, little endian)
// followed by that many `struct can_frame`s of that bus, in their order. A packet holds whole
// segments, at most kLinkPacketRecords records; a segment at most kLinkSegmentFrames frames. The
// hub arbitrates every bus by itself (identifier order, bus time) exactly as for per-bus clients;
// only the way to and from the hub is shared.
//
// Client side: HubLink owns the socket; openHubLink() gives one CanTransport per bus (a view of
// the link). A view's send / sendBatch stage the frames in the link; they go out in one packet at
// flushSends() (of any view), before a wait on the link (waitReadable), or when the staging
// buffer is full; a receive does not send them (the emulator answers several buses, then sends once). Received packets are split by bus into per-bus inboxes; a view returns its bus's
// frames (rxPending() tells a caller that frames wait there without the socket being readable).
// Not thread-safe: the views of one link belong to one thread.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "walk/can/transport.hpp"

namespace walk::can {

// CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG with every identifier bit: no frame a controller sends.
inline constexpr std::uint32_t kLinkHeaderId = 0xFFFFFFFFu;
inline constexpr int kLinkSegmentFrames = 63;
inline constexpr int kLinkPacketRecords = 256;  // 4 KiB

CanFrame linkHeader(int bus, int count);
inline bool isLinkHeader(const CanFrame& f) { return f.can_id == kLinkHeaderId; }
inline int linkHeaderBus(const CanFrame& f) { return f.data[0] | (f.data[1] << 8); }
inline int linkHeaderCount(const CanFrame& f) { return f.data[2] | (f.data[3] << 8); }

// Appends frame f of `bus` to a record buffer in link format: extends the open segment (index
// *open_segment, -1 = none) when it is of the same bus, not yet sent (index >= sent_head) and not
// full, else starts a new one.
void appendLinkRecord(std::vector<CanFrame>& records, int& open_segment, std::size_t sent_head, int bus, const CanFrame& f);
// Records [head, end) in whole segments: how many records from `head` fit one packet (<= max_records).
std::size_t linkPacketRecords(const std::vector<CanFrame>& records, std::size_t head, std::size_t max_records = kLinkPacketRecords);

class HubLink {
 public:
  // Connects to the hub's link address; throws std::system_error naming it.
  HubLink(const std::string& link_address, int n_buses);
  ~HubLink();
  HubLink(const HubLink&) = delete;
  HubLink& operator=(const HubLink&) = delete;

  int fd() const { return fd_; }
  int numBuses() const { return static_cast<int>(inbox_.size()); }
  const std::string& address() const { return address_; }
  // Stages up to n frames of `bus`; returns how many (fewer only when the staging buffer stays full).
  int stage(int bus, const CanFrame* frames, int n);
  // Sends what is staged (sendmmsg of whole-segment packets); waits up to 20 ms per attempt for room
  // in the hub's queue. True when nothing is left staged.
  bool flush();
  // Frames of `bus` from its inbox; when the inbox is empty, first reads what the socket has.
  // Returns how many (0 = nothing pending for this bus).
  int receive(int bus, CanFrame* frames, double* t_s, int max);
  bool pending(int bus) const { return inbox_[static_cast<std::size_t>(bus)].head < inbox_[static_cast<std::size_t>(bus)].frames.size(); }
  // Reads every packet waiting on the socket into the inboxes; false when the hub closed the link.
  bool readSocket();
  std::uint64_t packetsSent() const { return packets_sent_; }
  std::uint64_t packetsReceived() const { return packets_received_; }
  std::uint64_t malformed() const { return malformed_; }
  std::uint64_t dropped() const { return dropped_; }

 private:
  struct Inbox {
    std::vector<CanFrame> frames;
    std::vector<double> t_s;
    std::size_t head = 0;
  };
  std::string address_;
  int fd_ = -1;
  std::vector<CanFrame> tx_;  // staged records (link format)
  std::size_t tx_head_ = 0;
  int tx_open_ = -1;
  std::vector<CanFrame> rx_scratch_;  // kLinkRxPackets x kLinkPacketRecords, sized once
  std::vector<Inbox> inbox_;
  std::uint64_t packets_sent_ = 0, packets_received_ = 0, malformed_ = 0, dropped_ = 0;
};

// The CanTransport of bus `bus` over a shared HubLink.
class HubLinkTransport final : public CanTransport {
 public:
  HubLinkTransport(std::shared_ptr<HubLink> link, int bus, std::string name);
  const std::string& name() const override { return name_; }
  const char* kind() const override { return "userspace-link"; }
  SendResult send(const CanFrame& f) override;
  bool receive(CanFrame& f, double& t_s) override;
  int sendBatch(const CanFrame* frames, int n) override;
  int receiveBatch(CanFrame* frames, double* t_s, int max) override;
  bool waitReadable(double timeout_s) override;
  int fd() const override { return link_->fd(); }
  void setFilters(const std::vector<CanFilter>& filters) override { filters_ = filters; }
  void flushSends() override { link_->flush(); }
  bool rxPending() const override { return link_->pending(bus_); }
  int bus() const { return bus_; }
  HubLink& link() { return *link_; }

 private:
  std::shared_ptr<HubLink> link_;
  int bus_;
  std::string name_;
  std::vector<CanFilter> filters_;
};

// One HubLink to `link_address` and a transport per bus (bus index = position in bus_names, the
// hub's bus order).
std::vector<std::unique_ptr<CanTransport>> openHubLink(const std::string& link_address, const std::vector<std::string>& bus_names);

}  // namespace walk::can
