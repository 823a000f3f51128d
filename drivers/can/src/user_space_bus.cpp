// The user-space CAN bus: hub and client over UNIX SOCK_SEQPACKET (user_space_bus.hpp).
#include "walk/can/user_space_bus.hpp"

#include <cerrno>
#include <algorithm>
#include <chrono>
#include <cstring>
#include <system_error>

#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/un.h>
#include <unistd.h>

#include "socket_io.hpp"

namespace walk::can {
namespace {

// Packets read per recvmmsg / written per sendmmsg.
constexpr int kRxPackets = 16;
constexpr int kTxPackets = 16;
constexpr std::size_t kFrameBytes = sizeof(CanFrame);
constexpr std::size_t kMaxBacklog = 65536;

double monotonic_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

std::string BusHub::uniqueAddress(const std::string& tag) {
  static std::atomic<unsigned> counter{0};
  return "@walk-can-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + "-" + tag;
}

BusHub::BusHub(const std::string& address, double bitrate_bps) { open({{address, bitrate_bps, address}}, ""); }

BusHub::BusHub(const std::vector<HubBusSpec>& buses, const std::string& link_address) { open(buses, link_address); }

int BusHub::listenOn(const std::string& address) {
  const int fd = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd < 0) throw std::system_error(errno, std::generic_category(), "user-space CAN hub socket");
  sockaddr_un sa;
  const socklen_t len = detail::unixAddress(address, sa);
  if (address[0] != '@') unlink(address.c_str());
  if (bind(fd, reinterpret_cast<sockaddr*>(&sa), len) < 0 || listen(fd, 16) < 0) {
    const int e = errno;
    close(fd);
    throw std::system_error(e, std::generic_category(), "user-space CAN hub bind/listen at " + address);
  }
  detail::setNonBlocking(fd);
  return fd;
}

void BusHub::open(const std::vector<HubBusSpec>& buses, const std::string& link_address) {
  if (buses.empty()) throw std::invalid_argument("user-space CAN hub: no bus");
  rx_scratch_.resize(static_cast<std::size_t>(kRxPackets * kLinkPacketRecords));
  buses_.resize(buses.size());
  try {
    for (std::size_t b = 0; b < buses.size(); ++b) {
      if (!(buses[b].bitrate_bps > 0)) throw std::invalid_argument("user-space CAN hub: bus '" + buses[b].name + "' has bit rate " + std::to_string(buses[b].bitrate_bps));
      buses_[b].address = buses[b].address;
      buses_[b].arbiter = BusArbiter(buses[b].bitrate_bps, 0);
      buses_[b].listen_fd = listenOn(buses[b].address);
    }
    if (!link_address.empty()) {
      link_address_ = link_address;
      link_listen_fd_ = listenOn(link_address);
    }
  } catch (...) {
    for (Bus& b : buses_)
      if (b.listen_fd >= 0) close(b.listen_fd);
    throw;
  }
  n_listen_ = static_cast<int>(buses_.size()) + (link_listen_fd_ >= 0 ? 1 : 0);
  t0_s_ = monotonic_s();
}

BusHub::~BusHub() {
  for (const Client& c : clients_) close(c.fd);
  for (const Bus& b : buses_) {
    if (b.listen_fd >= 0) close(b.listen_fd);
    if (!b.address.empty() && b.address[0] != '@') unlink(b.address.c_str());
  }
  if (link_listen_fd_ >= 0) close(link_listen_fd_);
  if (!link_address_.empty() && link_address_[0] != '@') unlink(link_address_.c_str());
}

void BusHub::setLog(int bus, CandumpWriter* log, const std::string& iface) {
  Bus& b = buses_.at(static_cast<std::size_t>(bus));
  b.log = log;
  b.log_iface = iface;
}

void BusHub::acceptClients(int listen_fd, int bus) {
  for (;;) {
    const int fd = accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    const int buf = 1 << 20;
    setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &buf, sizeof buf);
    Client c{fd, bus, std::vector<int>(buses_.size(), -1), {}, 0, -1};
    for (std::size_t b = 0; b < buses_.size(); ++b)
      if (bus < 0 || static_cast<std::size_t>(bus) == b) c.ports[b] = buses_[b].arbiter.addPort();
    clients_.push_back(std::move(c));
  }
}

void BusHub::removeClient(std::size_t k) {
  close(clients_[k].fd);
  clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(k));
}

void BusHub::drainBacklog(Client& c) {
  // The frames in order, kFramesPerPacket to a packet (link: whole segments, kLinkPacketRecords
  // records), up to kTxPackets packets per sendmmsg.
  while (c.out_head < c.out.size()) {
    mmsghdr msgs[kTxPackets];
    iovec iov[kTxPackets];
    std::size_t records[kTxPackets];
    std::size_t at = c.out_head;
    int m = 0;
    for (; m < kTxPackets && at < c.out.size(); ++m) {
      records[m] = c.bus < 0 ? linkPacketRecords(c.out, at) : std::min<std::size_t>(kFramesPerPacket, c.out.size() - at);
      iov[m] = {&c.out[at], records[m] * kFrameBytes};
      msgs[m] = {};
      msgs[m].msg_hdr.msg_iov = &iov[m];
      msgs[m].msg_hdr.msg_iovlen = 1;
      at += records[m];
    }
    const int r = sendmmsg(c.fd, msgs, static_cast<unsigned>(m), MSG_DONTWAIT | MSG_NOSIGNAL);
    if (r <= 0) break;
    for (int i = 0; i < r; ++i) c.out_head += records[i];
    if (r < m) break;
  }
  if (c.out_head == c.out.size()) {
    c.out.clear();
    c.out_head = 0;
    c.open_segment = -1;
  } else {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++deferred_;
  }
}

void BusHub::deliver(Client& c, int bus, const CanFrame& f) {
  if (c.out.size() - c.out_head >= kMaxBacklog) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++buses_[static_cast<std::size_t>(bus)].stats.dropped;
    return;
  }
  if (c.bus < 0) appendLinkRecord(c.out, c.open_segment, c.out_head, bus, f);
  else c.out.push_back(f);
}

void BusHub::readClient(std::size_t k, short revents, double now_s) {
  Client& c = clients_[k];
  for (;;) {
    mmsghdr msgs[kRxPackets];
    iovec iov[kRxPackets];
    for (int i = 0; i < kRxPackets; ++i) {
      iov[i] = {&rx_scratch_[static_cast<std::size_t>(i * kLinkPacketRecords)], kLinkPacketRecords * kFrameBytes};
      msgs[i] = {};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
    }
    const int r = recvmmsg(c.fd, msgs, kRxPackets, MSG_DONTWAIT, nullptr);
    if (r > 0) {
      bool closed = false;
      for (int i = 0; i < r; ++i) {
        if (msgs[i].msg_len == 0) {
          closed = true;
          continue;
        }
        const std::size_t n = msgs[i].msg_len / kFrameBytes;  // a packet of n records
        const CanFrame* rec = &rx_scratch_[static_cast<std::size_t>(i * kLinkPacketRecords)];
        if (c.bus >= 0) {  // plain frames of its bus
          BusArbiter& a = buses_[static_cast<std::size_t>(c.bus)].arbiter;
          for (std::size_t j = 0; j < n; ++j) a.enqueue(c.ports[static_cast<std::size_t>(c.bus)], rec[j], now_s);
          continue;
        }
        for (std::size_t at = 0; at < n;) {  // link: segments
          const int bus = linkHeaderBus(rec[at]);
          const std::size_t count = static_cast<std::size_t>(linkHeaderCount(rec[at]));
          if (!isLinkHeader(rec[at]) || bus >= numBuses() || at + 1 + count > n) {
            std::lock_guard<std::mutex> lock(stats_mutex_);
            ++malformed_;
            break;
          }
          BusArbiter& a = buses_[static_cast<std::size_t>(bus)].arbiter;
          for (std::size_t j = 0; j < count; ++j) a.enqueue(c.ports[static_cast<std::size_t>(bus)], rec[at + 1 + j], now_s);
          at += 1 + count;
        }
      }
      if (closed) {
        c.fd = -c.fd - 1;
        return;
      }
      if (r == kRxPackets) continue;
      return;
    }
    const bool failed = r < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR;
    if (r == 0 || (failed && (revents & (POLLHUP | POLLERR)))) c.fd = -c.fd - 1;  // closed: removed by pollOnce
    return;
  }
}

int BusHub::pollOnce(double timeout_s) {
  fds_.clear();
  for (const Bus& b : buses_) fds_.push_back({b.listen_fd, POLLIN, 0});
  if (link_listen_fd_ >= 0) fds_.push_back({link_listen_fd_, POLLIN, 0});
  for (const Client& c : clients_) fds_.push_back({c.fd, static_cast<short>(POLLIN | (c.out_head < c.out.size() ? POLLOUT : 0)), 0});
  const int ms = timeout_s <= 0 ? 0 : static_cast<int>(timeout_s * 1e3 + 0.999);
  if (poll(fds_.data(), fds_.size(), ms) <= 0) return 0;
  const std::size_t n_fds = fds_.size(), L = static_cast<std::size_t>(n_listen_);
  for (std::size_t k = L; k < n_fds; ++k)
    if (fds_[k].revents & POLLOUT) drainBacklog(clients_[k - L]);
  const double now = monotonic_s() - t0_s_;
  // Read everything each client has sent: its controller FIFO on each of its buses.
  for (std::size_t k = L; k < n_fds; ++k)
    if (fds_[k].revents & (POLLIN | POLLHUP | POLLERR)) readClient(k - L, fds_[k].revents, now);
  for (std::size_t b = 0; b < buses_.size(); ++b)
    if (fds_[b].revents & POLLIN) acceptClients(buses_[b].listen_fd, static_cast<int>(b));
  if (link_listen_fd_ >= 0 && (fds_[buses_.size()].revents & POLLIN)) acceptClients(link_listen_fd_, -1);
  // Each wire: identifier order among the FIFO heads, bus time per frame.
  int delivered = 0;
  Transmission tx;
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    Bus& bus = buses_[b];
    while (bus.arbiter.transmit(tx)) {
      for (Client& c : clients_) {
        if (c.fd < 0 || c.ports[b] < 0 || c.ports[b] == tx.port) continue;
        deliver(c, static_cast<int>(b), tx.frame);
      }
      if (bus.log) bus.log->write(detail::realtimeNow_s(), bus.log_iface.c_str(), tx.frame);
      ++delivered;
      std::lock_guard<std::mutex> lock(stats_mutex_);
      bus.stats.max_wait_s = std::max(bus.stats.max_wait_s, tx.start_s - tx.queued_s);
    }
  }
  for (Client& c : clients_)
    if (c.fd >= 0) drainBacklog(c);
  for (std::size_t k = clients_.size(); k-- > 0;) {
    if (clients_[k].fd < 0) {
      clients_[k].fd = -clients_[k].fd - 1;
      removeClient(k);
    }
  }
  std::lock_guard<std::mutex> lock(stats_mutex_);
  for (std::size_t b = 0; b < buses_.size(); ++b) {
    Bus& bus = buses_[b];
    bus.stats.frames = bus.arbiter.frames();
    bus.stats.bits = bus.arbiter.bits();
    bus.stats.busy_s = bus.arbiter.busy_s();
    int n = 0;
    for (const Client& c : clients_) n += c.ports[b] >= 0 ? 1 : 0;
    bus.stats.clients = n;
  }
  return delivered;
}

void BusHub::run(std::stop_token stop) {
  while (!stop.stop_requested()) pollOnce(0.005);
}

HubStats BusHub::stats(int bus) const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  HubStats s = buses_.at(static_cast<std::size_t>(bus)).stats;
  s.deferred = deferred_;
  s.malformed = malformed_;
  s.elapsed_s = monotonic_s() - t0_s_;
  return s;
}

UserSpaceTransport::UserSpaceTransport(const std::string& address, const std::string& name)
    : name_(name.empty() ? address : name), rx_scratch_(static_cast<std::size_t>(kRxPackets * kFramesPerPacket)) {
  pending_.reserve(rx_scratch_.size());
  pending_t_.reserve(rx_scratch_.size());
  fd_ = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "user-space CAN client socket");
  sockaddr_un sa;
  const socklen_t len = detail::unixAddress(address, sa);
  if (connect(fd_, reinterpret_cast<sockaddr*>(&sa), len) < 0) {
    const int e = errno;
    close(fd_);
    fd_ = -1;
    throw std::system_error(e, std::generic_category(), "user-space CAN bus: connect to hub at " + address);
  }
  const int buf = 1 << 20;
  setsockopt(fd_, SOL_SOCKET, SO_SNDBUF, &buf, sizeof buf);
  detail::enableTimestamps(fd_);
  detail::setNonBlocking(fd_);
}

UserSpaceTransport::~UserSpaceTransport() {
  if (fd_ >= 0) close(fd_);
}

SendResult UserSpaceTransport::send(const CanFrame& f) {
  ssize_t n = ::send(fd_, &f, sizeof f, MSG_DONTWAIT | MSG_NOSIGNAL);
  if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
    // The hub's queue for us is full (max_dgram_qlen): wait briefly for it to read.
    pollfd p{fd_, POLLOUT, 0};
    if (poll(&p, 1, 20) > 0) n = ::send(fd_, &f, sizeof f, MSG_DONTWAIT | MSG_NOSIGNAL);
  }
  if (n == static_cast<ssize_t>(sizeof f)) {
    ++stats_.sent;
    return SendResult::Sent;
  }
  if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ENOBUFS) {
    ++stats_.queue_full;
    return SendResult::QueueFull;
  }
  return SendResult::Error;
}

bool UserSpaceTransport::receive(CanFrame& f, double& t_s) { return receiveBatch(&f, &t_s, 1) == 1; }

int UserSpaceTransport::sendBatch(const CanFrame* frames, int n) {
  // Packets of up to kFramesPerPacket frames, up to kTxPackets packets per sendmmsg: a cycle's
  // RPDOs + SYNC of one bus are one packet.
  int done = 0;
  for (int attempt = 0; done < n && attempt < 64; ++attempt) {
    mmsghdr msgs[kTxPackets];
    iovec iov[kTxPackets];
    int count[kTxPackets];
    int at = done, m = 0;
    for (; m < kTxPackets && at < n; ++m) {
      count[m] = std::min(kFramesPerPacket, n - at);
      iov[m] = {const_cast<CanFrame*>(frames + at), static_cast<std::size_t>(count[m]) * kFrameBytes};
      msgs[m] = {};
      msgs[m].msg_hdr.msg_iov = &iov[m];
      msgs[m].msg_hdr.msg_iovlen = 1;
      at += count[m];
    }
    const int r = sendmmsg(fd_, msgs, static_cast<unsigned>(m), MSG_DONTWAIT | MSG_NOSIGNAL);
    if (r > 0) {
      for (int i = 0; i < r; ++i) done += count[i];
      continue;
    }
    if (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK) break;
    // The hub's queue for us is full (max_dgram_qlen packets): wait for it to read.
    pollfd p{fd_, POLLOUT, 0};
    if (poll(&p, 1, 20) <= 0) break;
  }
  stats_.sent += static_cast<std::uint64_t>(done);
  if (done < n) ++stats_.queue_full;
  return done;
}

void UserSpaceTransport::keep(const CanFrame& f, double t_s) {
  if (pending_head_ > 0 && pending_head_ == pending_.size()) {
    pending_.clear();
    pending_t_.clear();
    pending_head_ = 0;
  }
  pending_.push_back(f);  // within the capacity reserved at construction
  pending_t_.push_back(t_s);
}

int UserSpaceTransport::receiveBatch(CanFrame* frames, double* t_s, int max) {
  int k = 0;
  while (k < max && pending_head_ < pending_.size()) {
    frames[k] = pending_[pending_head_];
    t_s[k] = pending_t_[pending_head_];
    ++pending_head_;
    ++k;
  }
  if (pending_head_ == pending_.size()) {
    pending_.clear();
    pending_t_.clear();
    pending_head_ = 0;
  }
  if (k == max) return k;
  // recvmmsg until the socket is empty (fewer packets than asked for) or the caller's buffer is
  // full; the rest of the last packets waits in pending_. A result below `max` means empty.
  for (;;) {
    mmsghdr msgs[kRxPackets];
    iovec iov[kRxPackets];
    alignas(cmsghdr) char control[kRxPackets][CMSG_SPACE(sizeof(timeval))];
    for (int i = 0; i < kRxPackets; ++i) {
      iov[i] = {&rx_scratch_[static_cast<std::size_t>(i * kFramesPerPacket)], kFramesPerPacket * kFrameBytes};
      msgs[i] = {};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
      msgs[i].msg_hdr.msg_control = control[i];
      msgs[i].msg_hdr.msg_controllen = sizeof control[i];
    }
    const int r = recvmmsg(fd_, msgs, kRxPackets, MSG_DONTWAIT, nullptr);
    if (r <= 0) break;
    for (int i = 0; i < r; ++i) {
      const std::size_t n = msgs[i].msg_len / kFrameBytes;
      if (n == 0) continue;
      double t = -1.0;
      for (cmsghdr* c = CMSG_FIRSTHDR(&msgs[i].msg_hdr); c; c = CMSG_NXTHDR(&msgs[i].msg_hdr, c)) {
        if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
          timeval tv{};
          std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
          t = static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
        }
      }
      if (t < 0) t = detail::realtimeNow_s();
      for (std::size_t j = 0; j < n; ++j) {
        const CanFrame& f = rx_scratch_[static_cast<std::size_t>(i * kFramesPerPacket) + j];
        if (!detail::passesFilters(filters_, f.can_id)) {
          ++stats_.filtered_out;
          continue;
        }
        ++stats_.received;
        if (k < max) {
          frames[k] = f;
          t_s[k] = t;
          ++k;
        } else {
          keep(f, t);
        }
      }
    }
    if (r < kRxPackets || k == max) break;
  }
  return k;
}

bool UserSpaceTransport::waitReadable(double timeout_s) { return detail::waitFd(fd_, timeout_s); }

}  // namespace walk::can
