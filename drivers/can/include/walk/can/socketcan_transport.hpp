#pragma once
// Kernel CAN (SocketCAN) raw socket transport.
//  - CAN_RAW_FILTER receive filters, CAN_RAW_ERR_FILTER for bus-off, controller and protocol
//    error frames (and "restarted"), consumed here and turned into busState();
//  - SO_TIMESTAMP receive timestamps read with recvmsg;
//  - CAN_RAW_RECV_OWN_MSGS: our own frames come back flagged MSG_CONFIRM when they have been
//    sent, which counts the frames still in the controller / qdisc (txIdle()); receive filters
//    must pass the identifiers we send, or txIdle() stays false;
//  - write() returning ENOBUFS (qdisc full, txqueuelen 10 by default, even on a blocking socket)
//    gives SendResult::QueueFull and the caller keeps the frame;
//  - bus-off: sending is refused (SendResult::BusOff) until the controller reports
//    CAN_ERR_RESTARTED (the interface's restart-ms, `ip link set canX type can restart-ms 100`) or a
//    frame is received again; reopen() closes and re-binds the socket.
// Construction throws std::system_error when the kernel has no CAN (EAFNOSUPPORT) or the interface
// does not exist (ENODEV), naming the interface.
#include <string>
#include <vector>

#include "walk/can/transport.hpp"

namespace walk::can {

class SocketCanTransport final : public CanTransport {
 public:
  explicit SocketCanTransport(const std::string& interface);
  ~SocketCanTransport() override;
  SocketCanTransport(const SocketCanTransport&) = delete;
  SocketCanTransport& operator=(const SocketCanTransport&) = delete;

  const std::string& name() const override { return interface_; }
  const char* kind() const override { return "socketcan"; }
  SendResult send(const CanFrame& f) override;
  bool receive(CanFrame& f, double& t_s) override;
  bool waitReadable(double timeout_s) override;
  int fd() const override { return fd_; }
  void setFilters(const std::vector<CanFilter>& filters) override;
  bool txIdle() const override { return in_flight_ == 0; }
  BusState busState() const override { return state_; }
  void reopen();

  // True when the kernel has CAN (socket(PF_CAN) works) and `interface` exists.
  static bool available(const std::string& interface, std::string* why = nullptr);

 private:
  void open();
  void handleErrorFrame(const CanFrame& f);

  std::string interface_;
  int fd_ = -1;
  int in_flight_ = 0;
  BusState state_ = BusState::ErrorActive;
  std::vector<CanFilter> filters_;
};

}  // namespace walk::can
