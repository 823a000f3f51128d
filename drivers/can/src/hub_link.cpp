// One connection to a BusHub for all its buses (hub_link.hpp).
#include "walk/can/hub_link.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <stdexcept>
#include <system_error>

#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include "socket_io.hpp"

namespace walk::can {
namespace {

constexpr int kLinkRxPackets = 16;
constexpr int kLinkTxPackets = 16;
constexpr std::size_t kRecordBytes = sizeof(CanFrame);
constexpr std::size_t kMaxStagedRecords = 1u << 16;
constexpr std::size_t kMaxInboxFrames = 1u << 16;

}  // namespace

CanFrame linkHeader(int bus, int count) {
  CanFrame h{};
  h.can_id = kLinkHeaderId;
  h.len = 0;
  h.data[0] = static_cast<std::uint8_t>(bus & 0xFF);
  h.data[1] = static_cast<std::uint8_t>((bus >> 8) & 0xFF);
  h.data[2] = static_cast<std::uint8_t>(count & 0xFF);
  h.data[3] = static_cast<std::uint8_t>((count >> 8) & 0xFF);
  return h;
}

void appendLinkRecord(std::vector<CanFrame>& records, int& open_segment, std::size_t sent_head, int bus, const CanFrame& f) {
  if (open_segment >= 0 && static_cast<std::size_t>(open_segment) >= sent_head && static_cast<std::size_t>(open_segment) < records.size()) {
    CanFrame& h = records[static_cast<std::size_t>(open_segment)];
    const int count = linkHeaderCount(h);
    if (linkHeaderBus(h) == bus && count < kLinkSegmentFrames) {
      h = linkHeader(bus, count + 1);
      records.push_back(f);
      return;
    }
  }
  open_segment = static_cast<int>(records.size());
  records.push_back(linkHeader(bus, 1));
  records.push_back(f);
}

std::size_t linkPacketRecords(const std::vector<CanFrame>& records, std::size_t head, std::size_t max_records) {
  std::size_t at = head;
  while (at < records.size()) {
    const std::size_t seg = 1 + static_cast<std::size_t>(linkHeaderCount(records[at]));
    if (at + seg - head > max_records) break;
    at += seg;
  }
  return at - head;
}

HubLink::HubLink(const std::string& link_address, int n_buses)
    : address_(link_address), rx_scratch_(static_cast<std::size_t>(kLinkRxPackets * kLinkPacketRecords)), inbox_(static_cast<std::size_t>(std::max(0, n_buses))) {
  if (n_buses < 1) throw std::invalid_argument("HubLink to " + link_address + ": " + std::to_string(n_buses) + " buses (need at least 1)");
  tx_.reserve(4096);
  for (Inbox& i : inbox_) {
    i.frames.reserve(4096);
    i.t_s.reserve(4096);
  }
  fd_ = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "user-space CAN link socket");
  sockaddr_un sa;
  const socklen_t len = detail::unixAddress(link_address, sa);
  if (connect(fd_, reinterpret_cast<sockaddr*>(&sa), len) < 0) {
    const int e = errno;
    close(fd_);
    fd_ = -1;
    throw std::system_error(e, std::generic_category(), "user-space CAN link: connect to hub at " + link_address);
  }
  const int buf = 1 << 20;
  setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &buf, sizeof buf);
  detail::enableTimestamps(fd_);
  detail::setNonBlocking(fd_);
}

HubLink::~HubLink() {
  if (fd_ >= 0) {
    flush();
    close(fd_);
  }
}

int HubLink::stage(int bus, const CanFrame* frames, int n) {
  if (bus < 0 || bus >= numBuses()) throw std::out_of_range("HubLink: bus " + std::to_string(bus) + " outside 0.." + std::to_string(numBuses() - 1));
  int k = 0;
  for (; k < n; ++k) {
    if (tx_.size() - tx_head_ >= kMaxStagedRecords && !flush()) break;
    appendLinkRecord(tx_, tx_open_, tx_head_, bus, frames[k]);
  }
  return k;
}

bool HubLink::flush() {
  for (int attempt = 0; tx_head_ < tx_.size() && attempt < 64; ++attempt) {
    mmsghdr msgs[kLinkTxPackets];
    iovec iov[kLinkTxPackets];
    std::size_t records[kLinkTxPackets];
    std::size_t at = tx_head_;
    int m = 0;
    for (; m < kLinkTxPackets && at < tx_.size(); ++m) {
      records[m] = linkPacketRecords(tx_, at);
      iov[m] = {&tx_[at], records[m] * kRecordBytes};
      msgs[m] = {};
      msgs[m].msg_hdr.msg_iov = &iov[m];
      msgs[m].msg_hdr.msg_iovlen = 1;
      at += records[m];
    }
    const int r = sendmmsg(fd_, msgs, static_cast<unsigned>(m), MSG_DONTWAIT | MSG_NOSIGNAL);
    if (r > 0) {
      for (int i = 0; i < r; ++i) tx_head_ += records[i];
      packets_sent_ += static_cast<std::uint64_t>(r);
      continue;
    }
    if (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK) break;
    // The hub's queue for us is full (max_dgram_qlen packets): wait for it to read.
    pollfd p{fd_, POLLOUT, 0};
    if (poll(&p, 1, 20) <= 0) break;
  }
  if (tx_head_ == tx_.size()) {
    tx_.clear();
    tx_head_ = 0;
    tx_open_ = -1;
    return true;
  }
  return false;
}

bool HubLink::readSocket() {
  for (;;) {
    mmsghdr msgs[kLinkRxPackets];
    iovec iov[kLinkRxPackets];
    alignas(cmsghdr) char control[kLinkRxPackets][CMSG_SPACE(sizeof(timeval))];
    for (int i = 0; i < kLinkRxPackets; ++i) {
      iov[i] = {&rx_scratch_[static_cast<std::size_t>(i * kLinkPacketRecords)], kLinkPacketRecords * kRecordBytes};
      msgs[i] = {};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
      msgs[i].msg_hdr.msg_control = control[i];
      msgs[i].msg_hdr.msg_controllen = sizeof control[i];
    }
    const int r = recvmmsg(fd_, msgs, kLinkRxPackets, MSG_DONTWAIT, nullptr);
    if (r <= 0) return !(r < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR);
    for (int i = 0; i < r; ++i) {
      const std::size_t n = msgs[i].msg_len / kRecordBytes;
      if (n == 0) return false;  // orderly close of the hub
      ++packets_received_;
      double t = detail::timestampOf(msgs[i].msg_hdr);
      const CanFrame* rec = &rx_scratch_[static_cast<std::size_t>(i * kLinkPacketRecords)];
      for (std::size_t at = 0; at < n;) {
        const int bus = linkHeaderBus(rec[at]);
        const std::size_t count = static_cast<std::size_t>(linkHeaderCount(rec[at]));
        if (!isLinkHeader(rec[at]) || bus >= numBuses() || at + 1 + count > n) {
          ++malformed_;
          break;
        }
        Inbox& box = inbox_[static_cast<std::size_t>(bus)];
        for (std::size_t j = 0; j < count; ++j) {
          if (box.frames.size() - box.head >= kMaxInboxFrames) {  // nobody reads this bus
            ++dropped_;
            continue;
          }
          box.frames.push_back(rec[at + 1 + j]);
          box.t_s.push_back(t);
        }
        at += 1 + count;
      }
    }
    if (r < kLinkRxPackets) return true;
  }
}

int HubLink::receive(int bus, CanFrame* frames, double* t_s, int max) {
  Inbox& box = inbox_[static_cast<std::size_t>(bus)];
  if (box.head == box.frames.size()) readSocket();
  int k = 0;
  while (k < max && box.head < box.frames.size()) {
    frames[k] = box.frames[box.head];
    t_s[k] = box.t_s[box.head];
    ++box.head;
    ++k;
  }
  if (box.head == box.frames.size()) {
    box.frames.clear();
    box.t_s.clear();
    box.head = 0;
  }
  return k;
}

HubLinkTransport::HubLinkTransport(std::shared_ptr<HubLink> link, int bus, std::string name) : link_(std::move(link)), bus_(bus), name_(std::move(name)) {
  if (!link_) throw std::invalid_argument("HubLinkTransport '" + name_ + "': no link");
  if (bus < 0 || bus >= link_->numBuses())
    throw std::out_of_range("HubLinkTransport '" + name_ + "': bus " + std::to_string(bus) + " outside 0.." + std::to_string(link_->numBuses() - 1));
}

SendResult HubLinkTransport::send(const CanFrame& f) { return sendBatch(&f, 1) == 1 ? SendResult::Sent : SendResult::QueueFull; }

int HubLinkTransport::sendBatch(const CanFrame* frames, int n) {
  const int k = link_->stage(bus_, frames, n);
  stats_.sent += static_cast<std::uint64_t>(k);
  if (k < n) ++stats_.queue_full;
  return k;
}

bool HubLinkTransport::receive(CanFrame& f, double& t_s) { return receiveBatch(&f, &t_s, 1) == 1; }

int HubLinkTransport::receiveBatch(CanFrame* frames, double* t_s, int max) {
  // Filtered frames are consumed here (CAN_RAW_FILTER semantics). A result below `max` means the
  // bus's inbox is empty (the socket is read only when it was empty: no empty recvmmsg).
  int k = 0;
  while (k < max) {
    const int asked = max - k;
    const int n = link_->receive(bus_, frames + k, t_s + k, asked);
    int kept = k;
    for (int i = k; i < k + n; ++i) {
      if (!detail::passesFilters(filters_, frames[i].can_id)) {
        ++stats_.filtered_out;
        continue;
      }
      frames[kept] = frames[i];
      t_s[kept] = t_s[i];
      ++kept;
    }
    stats_.received += static_cast<std::uint64_t>(kept - k);
    k = kept;
    if (n < asked) break;
  }
  return k;
}

bool HubLinkTransport::waitReadable(double timeout_s) {
  link_->flush();
  if (link_->pending(bus_)) return true;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(std::max(0.0, timeout_s));
  for (;;) {
    const double left = std::chrono::duration<double>(end - std::chrono::steady_clock::now()).count();
    if (!detail::waitFd(link_->fd(), std::max(0.0, left))) return false;
    link_->readSocket();
    if (link_->pending(bus_)) return true;
    if (left <= 0.0) return false;
  }
}

std::vector<std::unique_ptr<CanTransport>> openHubLink(const std::string& link_address, const std::vector<std::string>& bus_names) {
  auto link = std::make_shared<HubLink>(link_address, static_cast<int>(bus_names.size()));
  std::vector<std::unique_ptr<CanTransport>> out;
  for (std::size_t b = 0; b < bus_names.size(); ++b) out.push_back(std::make_unique<HubLinkTransport>(link, static_cast<int>(b), bus_names[b]));
  return out;
}

}  // namespace walk::can
