#pragma once
// Bus load of a configuration, from worst-case frame bit counts (frame.hpp: 47 + 8 n + stuff bits)
// and the rate of every frame the master and the nodes send:
//   SYNC (0 bytes) and per joint RPDO1 + TPDO1 (8 bytes each) at the control rate;
//   per node a heartbeat (1 byte) every heartbeat period and TPDO2 (4 bytes, statusword on change)
//   at most status_event_rate_hz; the SDO budget (8-byte frames) per bus.
// A configuration above max_bus_load (80%) on any bus is refused.
#include <string>
#include <vector>

#include "walk/can/can_config.hpp"

namespace walk::can {

struct BusLoadTerm {
  const char* what;
  double frames_per_s;
  int bits_per_frame;
  double bits_per_s() const { return frames_per_s * bits_per_frame; }
};

struct BusLoad {
  std::string bus;
  int joints = 0;
  double rate_hz = 0.0;
  double bitrate_bps = 0.0;
  std::vector<BusLoadTerm> terms;
  double bits_per_s = 0.0;
  double load = 0.0;  // bits_per_s / bitrate_bps
  double cycle_bits = 0.0;  // bits of one control cycle's SYNC + PDOs
  std::string describe() const;  // "bus0: 12 joints at 200 Hz: 685800 bit/s of 1000000 (68.6%) = ..."
};

BusLoad computeBusLoad(const BusConfig& bus, const CanConfig& config);
std::vector<BusLoad> computeBusLoads(const CanConfig& config);
// Throws std::invalid_argument with the numbers of every bus above config.max_bus_load.
std::vector<BusLoad> checkBusLoads(const CanConfig& config);

}  // namespace walk::can
