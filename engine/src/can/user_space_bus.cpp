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

double monotonic_s() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

socklen_t makeAddress(const std::string& address, sockaddr_un& sa) {
  std::memset(&sa, 0, sizeof sa);
  sa.sun_family = AF_UNIX;
  if (address.empty() || address.size() >= sizeof(sa.sun_path)) throw std::invalid_argument("user-space CAN bus: bad socket address '" + address + "'");
  std::memcpy(sa.sun_path, address.data(), address.size());
  if (address[0] == '@') sa.sun_path[0] = '\0';  // abstract namespace
  return static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address.size() + (address[0] == '@' ? 0 : 1));
}

}  // namespace

std::string BusHub::uniqueAddress(const std::string& tag) {
  static std::atomic<unsigned> counter{0};
  return "@walk-can-" + std::to_string(getpid()) + "-" + std::to_string(counter++) + "-" + tag;
}

BusHub::BusHub(const std::string& address, double bitrate_bps)
    : address_(address), arbiter_(bitrate_bps, 0), rx_scratch_(static_cast<std::size_t>(kRxPackets * kFramesPerPacket)) {
  listen_fd_ = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  if (listen_fd_ < 0) throw std::system_error(errno, std::generic_category(), "user-space CAN hub socket");
  sockaddr_un sa;
  const socklen_t len = makeAddress(address, sa);
  if (address[0] != '@') unlink(address.c_str());
  if (bind(listen_fd_, reinterpret_cast<sockaddr*>(&sa), len) < 0 || listen(listen_fd_, 16) < 0) {
    const int e = errno;
    close(listen_fd_);
    throw std::system_error(e, std::generic_category(), "user-space CAN hub bind/listen at " + address);
  }
  detail::setNonBlocking(listen_fd_);
  t0_s_ = monotonic_s();
}

BusHub::~BusHub() {
  for (const Client& c : clients_) close(c.fd);
  if (listen_fd_ >= 0) close(listen_fd_);
  if (!address_.empty() && address_[0] != '@') unlink(address_.c_str());
}

void BusHub::setLog(CandumpWriter* log, const std::string& iface) {
  log_ = log;
  log_iface_ = iface;
}

void BusHub::acceptClients() {
  for (;;) {
    const int fd = accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (fd < 0) return;
    const int buf = 1 << 20;
    setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &buf, sizeof buf);
    clients_.push_back({fd, arbiter_.addPort(), {}});
  }
}

void BusHub::removeClient(std::size_t k) {
  close(clients_[k].fd);
  clients_.erase(clients_.begin() + static_cast<std::ptrdiff_t>(k));
}

void BusHub::drainBacklog(Client& c) {
  // The frames in order, kFramesPerPacket to a packet, up to kTxPackets packets per sendmmsg.
  while (c.out_head < c.out.size()) {
    mmsghdr msgs[kTxPackets];
    iovec iov[kTxPackets];
    std::size_t frames[kTxPackets];
    std::size_t at = c.out_head;
    int m = 0;
    for (; m < kTxPackets && at < c.out.size(); ++m) {
      frames[m] = std::min<std::size_t>(kFramesPerPacket, c.out.size() - at);
      iov[m] = {&c.out[at], frames[m] * kFrameBytes};
      msgs[m] = {};
      msgs[m].msg_hdr.msg_iov = &iov[m];
      msgs[m].msg_hdr.msg_iovlen = 1;
      at += frames[m];
    }
    const int r = sendmmsg(c.fd, msgs, static_cast<unsigned>(m), MSG_DONTWAIT | MSG_NOSIGNAL);
    if (r <= 0) break;
    for (int i = 0; i < r; ++i) c.out_head += frames[i];
    if (r < m) break;
  }
  if (c.out_head == c.out.size()) {
    c.out.clear();
    c.out_head = 0;
  } else {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.deferred;
  }
}

void BusHub::deliver(Client& c, const CanFrame& f) {
  if (c.out.size() - c.out_head >= 65536) {
    std::lock_guard<std::mutex> lock(stats_mutex_);
    ++stats_.dropped;
    return;
  }
  c.out.push_back(f);
}

void BusHub::readClient(std::size_t k, short revents, double now_s) {
  Client& c = clients_[k];
  for (;;) {
    mmsghdr msgs[kRxPackets];
    iovec iov[kRxPackets];
    for (int i = 0; i < kRxPackets; ++i) {
      iov[i] = {&rx_scratch_[static_cast<std::size_t>(i * kFramesPerPacket)], kFramesPerPacket * kFrameBytes};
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
        const std::size_t n = msgs[i].msg_len / kFrameBytes;  // a packet of n frames
        for (std::size_t j = 0; j < n; ++j) arbiter_.enqueue(c.port, rx_scratch_[static_cast<std::size_t>(i * kFramesPerPacket) + j], now_s);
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
  fds_.push_back({listen_fd_, POLLIN, 0});
  for (const Client& c : clients_) fds_.push_back({c.fd, static_cast<short>(POLLIN | (c.out_head < c.out.size() ? POLLOUT : 0)), 0});
  const int ms = timeout_s <= 0 ? 0 : static_cast<int>(timeout_s * 1e3 + 0.999);
  if (poll(fds_.data(), fds_.size(), ms) <= 0) return 0;
  const std::size_t n_fds = fds_.size();
  for (std::size_t k = 1; k < n_fds; ++k)
    if (fds_[k].revents & POLLOUT) drainBacklog(clients_[k - 1]);
  const short listen_revents = fds_[0].revents;
  const double now = monotonic_s() - t0_s_;
  // Read everything each client has sent: its controller FIFO.
  for (std::size_t k = 1; k < n_fds; ++k)
    if (fds_[k].revents & (POLLIN | POLLHUP | POLLERR)) readClient(k - 1, fds_[k].revents, now);
  if (listen_revents & POLLIN) acceptClients();
  // The wire: identifier order among the FIFO heads, bus time per frame.
  int delivered = 0;
  Transmission tx;
  while (arbiter_.transmit(tx)) {
    for (Client& c : clients_) {
      if (c.port == tx.port || c.fd < 0) continue;
      deliver(c, tx.frame);
    }
    if (log_) log_->write(detail::realtimeNow_s(), log_iface_.c_str(), tx.frame);
    ++delivered;
    std::lock_guard<std::mutex> lock(stats_mutex_);
    stats_.max_wait_s = std::max(stats_.max_wait_s, tx.start_s - tx.queued_s);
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
  stats_.frames = arbiter_.frames();
  stats_.bits = arbiter_.bits();
  stats_.busy_s = arbiter_.busy_s();
  stats_.clients = static_cast<int>(clients_.size());
  return delivered;
}

void BusHub::run(std::stop_token stop) {
  while (!stop.stop_requested()) pollOnce(0.005);
}

HubStats BusHub::stats() const {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  HubStats s = stats_;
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
  const socklen_t len = makeAddress(address, sa);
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
