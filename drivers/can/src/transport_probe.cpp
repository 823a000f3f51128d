// SocketCAN-or-user-space probe (transport_probe.hpp).
#include "walk/can/transport_probe.hpp"

#include "walk/can/socketcan_transport.hpp"
#include "walk/can/user_space_bus.hpp"

namespace walk::can {

TransportChoice openTransport(const std::string& interface, const std::string& hub_address, const std::string& bus_name) {
  TransportChoice c;
  std::string why;
  if (!interface.empty() && SocketCanTransport::available(interface, &why)) {
    c.transport = std::make_unique<SocketCanTransport>(interface);
    c.reason = "socketcan " + interface;
    return c;
  }
  c.transport = std::make_unique<UserSpaceTransport>(hub_address, bus_name.empty() ? interface : bus_name);
  c.reason = "user-space bus at " + hub_address + " (SocketCAN not used: " + why + ")";
  return c;
}

}  // namespace walk::can
