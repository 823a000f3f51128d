#pragma once
// Frame I/O shared by both transports (private to walk_can): recvmsg with the SO_TIMESTAMP
// control message, poll() waiting, UNIX socket addresses and the CAN_RAW_FILTER test applied in
// user space.
#include <cstdint>
#include <string>
#include <vector>

#include <sys/socket.h>
#include <sys/un.h>

#include "walk/can/transport.hpp"

namespace walk::can::detail {

enum class RecvStatus { Frame, Empty, Closed, Error };
// Reads one 16-byte frame; t_s from SO_TIMESTAMP when present, else the current CLOCK_REALTIME;
// *msg_flags gets recvmsg's flags (MSG_CONFIRM marks a SocketCAN TX echo).
RecvStatus recvFrame(int fd, CanFrame& f, double& t_s, int* msg_flags = nullptr);
// The SO_TIMESTAMP of a received message (CLOCK_REALTIME seconds); the current time when absent.
double timestampOf(msghdr& msg);
bool waitFd(int fd, double timeout_s);
void enableTimestamps(int fd);
void setNonBlocking(int fd);
bool passesFilters(const std::vector<CanFilter>& filters, std::uint32_t can_id);
double realtimeNow_s();
// "@name": Linux abstract socket; anything else a filesystem path. Throws std::invalid_argument
// for an empty or too long address.
socklen_t unixAddress(const std::string& address, sockaddr_un& sa);

}  // namespace walk::can::detail
