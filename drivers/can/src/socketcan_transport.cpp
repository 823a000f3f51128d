// SocketCAN raw socket transport (socketcan_transport.hpp).
#include "walk/can/socketcan_transport.hpp"

#include <cerrno>
#include <cstring>
#include <system_error>

#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <unistd.h>

#include "socket_io.hpp"

namespace walk::can {

const char* busStateName(BusState s) {
  switch (s) {
    case BusState::ErrorActive: return "error active";
    case BusState::ErrorWarning: return "error warning";
    case BusState::ErrorPassive: return "error passive";
    case BusState::BusOff: return "bus off";
  }
  return "?";
}

bool SocketCanTransport::available(const std::string& interface, std::string* why) {
  const int fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd < 0) {
    if (why) *why = std::string("socket(PF_CAN, SOCK_RAW, CAN_RAW): ") + std::strerror(errno);
    return false;
  }
  close(fd);
  if (if_nametoindex(interface.c_str()) == 0) {
    if (why) *why = "no network interface named '" + interface + "'";
    return false;
  }
  return true;
}

SocketCanTransport::SocketCanTransport(const std::string& interface) : interface_(interface) { open(); }

SocketCanTransport::~SocketCanTransport() {
  if (fd_ >= 0) close(fd_);
}

void SocketCanTransport::open() {
  if (interface_.size() >= IFNAMSIZ) throw std::system_error(ENAMETOOLONG, std::generic_category(), "SocketCAN interface name '" + interface_ + "'");
  fd_ = socket(PF_CAN, SOCK_RAW, CAN_RAW);
  if (fd_ < 0) throw std::system_error(errno, std::generic_category(), "SocketCAN socket for " + interface_ + " (does the kernel have CAN?)");
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, interface_.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd_, SIOCGIFINDEX, &ifr) < 0) {
    const int e = errno;
    close(fd_);
    fd_ = -1;
    throw std::system_error(e, std::generic_category(), "SocketCAN interface " + interface_);
  }
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  const can_err_mask_t err_mask = CAN_ERR_TX_TIMEOUT | CAN_ERR_CRTL | CAN_ERR_PROT | CAN_ERR_BUSOFF | CAN_ERR_BUSERROR | CAN_ERR_RESTARTED;
  setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask);
  const int on = 1;
  setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &on, sizeof on);
  detail::enableTimestamps(fd_);
  if (bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    const int e = errno;
    close(fd_);
    fd_ = -1;
    throw std::system_error(e, std::generic_category(), "bind SocketCAN " + interface_);
  }
  detail::setNonBlocking(fd_);
  if (!filters_.empty()) setFilters(filters_);
  in_flight_ = 0;
}

void SocketCanTransport::reopen() {
  if (fd_ >= 0) close(fd_);
  fd_ = -1;
  state_ = BusState::ErrorActive;
  open();
}

void SocketCanTransport::setFilters(const std::vector<CanFilter>& filters) {
  filters_ = filters;
  std::vector<can_filter> k;
  for (const CanFilter& f : filters) k.push_back(can_filter{f.id, f.mask});
  if (setsockopt(fd_, SOL_CAN_RAW, CAN_RAW_FILTER, k.empty() ? nullptr : k.data(), static_cast<socklen_t>(k.size() * sizeof(can_filter))) < 0)
    throw std::system_error(errno, std::generic_category(), "CAN_RAW_FILTER on " + interface_);
}

SendResult SocketCanTransport::send(const CanFrame& f) {
  if (state_ == BusState::BusOff) return SendResult::BusOff;
  const ssize_t n = write(fd_, &f, sizeof f);
  if (n == static_cast<ssize_t>(sizeof f)) {
    ++stats_.sent;
    ++in_flight_;
    return SendResult::Sent;
  }
  if (errno == ENOBUFS || errno == EAGAIN) {
    ++stats_.queue_full;
    return SendResult::QueueFull;
  }
  if (errno == ENETDOWN) return SendResult::BusOff;
  return SendResult::Error;
}

void SocketCanTransport::handleErrorFrame(const CanFrame& f) {
  ++stats_.error_frames;
  if (f.can_id & CAN_ERR_BUSOFF) {
    if (state_ != BusState::BusOff) ++stats_.bus_off_events;
    state_ = BusState::BusOff;
    in_flight_ = 0;
    return;
  }
  if (f.can_id & CAN_ERR_RESTARTED) {
    state_ = BusState::ErrorActive;
    return;
  }
  if (f.can_id & CAN_ERR_CRTL) {
    const std::uint8_t c = f.data[1];
    if (c & (CAN_ERR_CRTL_RX_PASSIVE | CAN_ERR_CRTL_TX_PASSIVE)) state_ = BusState::ErrorPassive;
    else if (c & (CAN_ERR_CRTL_RX_WARNING | CAN_ERR_CRTL_TX_WARNING)) state_ = BusState::ErrorWarning;
#ifdef CAN_ERR_CRTL_ACTIVE
    else if (c & CAN_ERR_CRTL_ACTIVE) state_ = BusState::ErrorActive;
#endif
  }
}

bool SocketCanTransport::receive(CanFrame& f, double& t_s) {
  for (;;) {
    int flags = 0;
    const detail::RecvStatus s = detail::recvFrame(fd_, f, t_s, &flags);
    if (s != detail::RecvStatus::Frame) return false;
    if (f.can_id & CAN_ERR_FLAG) {
      handleErrorFrame(f);
      continue;
    }
    if (flags & MSG_CONFIRM) {  // our own frame has left the controller
      if (in_flight_ > 0) --in_flight_;
      continue;
    }
    if (state_ == BusState::BusOff) state_ = BusState::ErrorActive;  // traffic again: the controller restarted
    ++stats_.received;
    return true;
  }
}

bool SocketCanTransport::waitReadable(double timeout_s) { return detail::waitFd(fd_, timeout_s); }

}  // namespace walk::can
