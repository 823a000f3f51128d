#pragma once
// Run-time choice of transport for a bus: SocketCAN when the kernel has CAN and the bus's named
// interface exists, else the user-space bus hub at `hub_address`.
#include <memory>
#include <string>

#include "walk/can/transport.hpp"

namespace walk::can {

struct TransportChoice {
  std::unique_ptr<CanTransport> transport;
  std::string reason;  // why this kind was chosen ("socketcan can0" / "no CAN in the kernel: ...")
};

// Throws std::system_error when neither works (naming the interface and the hub address).
TransportChoice openTransport(const std::string& interface, const std::string& hub_address, const std::string& bus_name = "");

}  // namespace walk::can
