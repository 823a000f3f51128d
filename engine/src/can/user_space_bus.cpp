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

BusHub::BusHub(const std::string& address, double bitrate_bps) : address_(address), arbiter_(bitrate_bps, 0) {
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
  constexpr std::size_t kMax = 64;
  while (c.out_head < c.out.size()) {
    mmsghdr msgs[kMax];
    iovec iov[kMax];
    const std::size_t m = std::min(kMax, c.out.size() - c.out_head);
    for (std::size_t i = 0; i < m; ++i) {
      iov[i] = {&c.out[c.out_head + i], sizeof(CanFrame)};
      msgs[i] = {};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
    }
    const int r = sendmmsg(c.fd, msgs, static_cast<unsigned>(m), MSG_DONTWAIT | MSG_NOSIGNAL);
    if (r <= 0) break;
    c.out_head += static_cast<std::size_t>(r);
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

int BusHub::pollOnce(double timeout_s) {
  std::vector<pollfd> fds;
  fds.reserve(clients_.size() + 1);
  fds.push_back({listen_fd_, POLLIN, 0});
  for (const Client& c : clients_) fds.push_back({c.fd, static_cast<short>(POLLIN | (c.out_head < c.out.size() ? POLLOUT : 0)), 0});
  const int ms = timeout_s <= 0 ? 0 : static_cast<int>(timeout_s * 1e3 + 0.999);
  if (poll(fds.data(), fds.size(), ms) <= 0) return 0;
  for (std::size_t k = 1; k < fds.size(); ++k)
    if (fds[k].revents & POLLOUT) drainBacklog(clients_[k - 1]);
  if (fds[0].revents & POLLIN) acceptClients();
  const double now = monotonic_s() - t0_s_;
  // Read everything each client has sent: its controller FIFO.
  for (std::size_t k = 1; k < fds.size(); ++k) {
    if (!(fds[k].revents & (POLLIN | POLLHUP | POLLERR))) continue;
    for (;;) {
      constexpr int kMax = 64;
      CanFrame f[kMax];
      mmsghdr msgs[kMax];
      iovec iov[kMax];
      for (int i = 0; i < kMax; ++i) {
        iov[i] = {&f[i], sizeof(CanFrame)};
        msgs[i] = {};
        msgs[i].msg_hdr.msg_iov = &iov[i];
        msgs[i].msg_hdr.msg_iovlen = 1;
      }
      const int r = recvmmsg(clients_[k - 1].fd, msgs, kMax, MSG_DONTWAIT, nullptr);
      if (r > 0) {
        bool closed = false;
        for (int i = 0; i < r; ++i) {
          if (msgs[i].msg_len == sizeof(CanFrame)) arbiter_.enqueue(clients_[k - 1].port, f[i], now);
          else if (msgs[i].msg_len == 0) closed = true;
        }
        if (closed) {
          clients_[k - 1].fd = -clients_[k - 1].fd - 1;
          break;
        }
        if (r == kMax) continue;
        break;
      }
      const bool failed = r < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR;
      if (r == 0 || (failed && (fds[k].revents & (POLLHUP | POLLERR)))) clients_[k - 1].fd = -clients_[k - 1].fd - 1;  // closed: removed below
      break;
    }
  }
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

UserSpaceTransport::UserSpaceTransport(const std::string& address, const std::string& name) : name_(name.empty() ? address : name) {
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

bool UserSpaceTransport::receive(CanFrame& f, double& t_s) {
  for (;;) {
    if (detail::recvFrame(fd_, f, t_s) != detail::RecvStatus::Frame) return false;
    if (!detail::passesFilters(filters_, f.can_id)) {
      ++stats_.filtered_out;
      continue;
    }
    ++stats_.received;
    return true;
  }
}

int UserSpaceTransport::sendBatch(const CanFrame* frames, int n) {
  constexpr int kMax = 64;
  int done = 0;
  for (int attempt = 0; done < n && attempt < 64; ++attempt) {
    mmsghdr msgs[kMax];
    iovec iov[kMax];
    const int m = std::min(kMax, n - done);
    for (int i = 0; i < m; ++i) {
      iov[i] = {const_cast<CanFrame*>(&frames[done + i]), sizeof(CanFrame)};
      msgs[i] = {};
      msgs[i].msg_hdr.msg_iov = &iov[i];
      msgs[i].msg_hdr.msg_iovlen = 1;
    }
    const int r = sendmmsg(fd_, msgs, static_cast<unsigned>(m), MSG_DONTWAIT | MSG_NOSIGNAL);
    if (r > 0) {
      done += r;
      stats_.sent += static_cast<std::uint64_t>(r);
      continue;
    }
    if (r < 0 && errno != EAGAIN && errno != EWOULDBLOCK) break;
    // The hub's queue for us is full (max_dgram_qlen): wait for it to read.
    pollfd p{fd_, POLLOUT, 0};
    if (poll(&p, 1, 20) <= 0) break;
  }
  if (done < n) ++stats_.queue_full;
  return done;
}

int UserSpaceTransport::receiveBatch(CanFrame* frames, double* t_s, int max) {
  constexpr int kMax = 64;
  mmsghdr msgs[kMax];
  iovec iov[kMax];
  alignas(cmsghdr) char control[kMax][CMSG_SPACE(sizeof(timeval))];
  const int m = std::min(kMax, max);
  for (int i = 0; i < m; ++i) {
    iov[i] = {&frames[i], sizeof(CanFrame)};
    msgs[i] = {};
    msgs[i].msg_hdr.msg_iov = &iov[i];
    msgs[i].msg_hdr.msg_iovlen = 1;
    msgs[i].msg_hdr.msg_control = control[i];
    msgs[i].msg_hdr.msg_controllen = sizeof control[i];
  }
  const int r = recvmmsg(fd_, msgs, static_cast<unsigned>(m), MSG_DONTWAIT, nullptr);
  if (r <= 0) return 0;
  int kept = 0;
  for (int i = 0; i < r; ++i) {
    if (msgs[i].msg_len < sizeof(CanFrame)) continue;
    double t = -1.0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&msgs[i].msg_hdr); c; c = CMSG_NXTHDR(&msgs[i].msg_hdr, c)) {
      if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
        timeval tv{};
        std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
        t = static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
      }
    }
    if (!detail::passesFilters(filters_, frames[i].can_id)) {
      ++stats_.filtered_out;
      continue;
    }
    if (kept != i) frames[kept] = frames[i];
    t_s[kept] = t >= 0 ? t : detail::realtimeNow_s();
    ++kept;
  }
  stats_.received += static_cast<std::uint64_t>(kept);
  return kept;
}

bool UserSpaceTransport::waitReadable(double timeout_s) { return detail::waitFd(fd_, timeout_s); }

}  // namespace walk::can
