// recvmsg + SO_TIMESTAMP frame reading, poll() waiting and CAN_RAW_FILTER matching.
#include "socket_io.hpp"

#include <cerrno>
#include <cmath>
#include <cstddef>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <sys/uio.h>

namespace walk::can {

int CanTransport::sendBatch(const CanFrame* frames, int n) {
  int k = 0;
  while (k < n && send(frames[k]) == SendResult::Sent) ++k;
  return k;
}

int CanTransport::receiveBatch(CanFrame* frames, double* t_s, int max) {
  int k = 0;
  while (k < max && receive(frames[k], t_s[k])) ++k;
  return k;
}

}  // namespace walk::can

namespace walk::can::detail {

double realtimeNow_s() {
  timespec ts{};
  clock_gettime(CLOCK_REALTIME, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

RecvStatus recvFrame(int fd, CanFrame& f, double& t_s, int* msg_flags) {
  iovec iov{&f, sizeof f};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timeval))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = control;
  msg.msg_controllen = sizeof control;
  const ssize_t n = recvmsg(fd, &msg, MSG_DONTWAIT);
  if (n < 0) return (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR) ? RecvStatus::Empty : RecvStatus::Error;
  if (n == 0) return RecvStatus::Closed;
  if (static_cast<std::size_t>(n) < sizeof f) return RecvStatus::Error;
  if (msg_flags) *msg_flags = msg.msg_flags;
  t_s = -1.0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      t_s = static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
    }
  }
  if (t_s < 0) t_s = realtimeNow_s();
  return RecvStatus::Frame;
}

double timestampOf(msghdr& msg) {
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level == SOL_SOCKET && c->cmsg_type == SO_TIMESTAMP) {
      timeval tv{};
      std::memcpy(&tv, CMSG_DATA(c), sizeof tv);
      return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec);
    }
  }
  return realtimeNow_s();
}

socklen_t unixAddress(const std::string& address, sockaddr_un& sa) {
  std::memset(&sa, 0, sizeof sa);
  sa.sun_family = AF_UNIX;
  if (address.empty() || address.size() >= sizeof(sa.sun_path)) throw std::invalid_argument("user-space CAN bus: bad socket address '" + address + "'");
  std::memcpy(sa.sun_path, address.data(), address.size());
  if (address[0] == '@') sa.sun_path[0] = '\0';  // abstract namespace
  return static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + address.size() + (address[0] == '@' ? 0 : 1));
}

bool waitFd(int fd, double timeout_s) {
  pollfd p{fd, POLLIN, 0};
  const int ms = timeout_s <= 0 ? 0 : static_cast<int>(std::ceil(timeout_s * 1e3));
  const int r = poll(&p, 1, ms);
  return r > 0 && (p.revents & (POLLIN | POLLHUP | POLLERR));
}

void enableTimestamps(int fd) {
  const int on = 1;
  setsockopt(fd, SOL_SOCKET, SO_TIMESTAMP, &on, sizeof on);
}

void setNonBlocking(int fd) { fcntl(fd, F_SETFL, fcntl(fd, F_GETFL, 0) | O_NONBLOCK); }

bool passesFilters(const std::vector<CanFilter>& filters, std::uint32_t can_id) {
  if (filters.empty()) return true;
  for (const CanFilter& flt : filters)
    if ((can_id & flt.mask) == (flt.id & flt.mask)) return true;
  return false;
}

}  // namespace walk::can::detail
