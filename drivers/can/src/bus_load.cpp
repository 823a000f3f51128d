// Bus load from worst-case frame bit counts (bus_load.hpp).
#include "walk/can/bus_load.hpp"

#include <cstdio>
#include <stdexcept>

#include "walk/can/frame.hpp"

namespace walk::can {

std::string BusLoad::describe() const {
  char head[256];
  std::snprintf(head, sizeof head, "%s: %d joints at %.0f Hz: %.0f bit/s of %.0f (%.1f%%) =", bus.c_str(), joints, rate_hz, bits_per_s, bitrate_bps, 100.0 * load);
  std::string s = head;
  for (const BusLoadTerm& t : terms) {
    char part[128];
    std::snprintf(part, sizeof part, " %s %.0f/s x %d bit", t.what, t.frames_per_s, t.bits_per_frame);
    s += part;
    if (&t != &terms.back()) s += " +";
  }
  return s;
}

BusLoad computeBusLoad(const BusConfig& bus, const CanConfig& config) {
  BusLoad l;
  l.bus = bus.name;
  l.joints = static_cast<int>(bus.joints.size());
  l.rate_hz = 1.0 / config.control_period_s;
  l.bitrate_bps = bus.bitrate_bps;
  const double n = l.joints;
  l.terms = {
      {"SYNC", l.rate_hz, worstCaseFrameBits(0)},
      {"RPDO1", n * l.rate_hz, worstCaseFrameBits(8)},
      {"TPDO1", n * l.rate_hz, worstCaseFrameBits(8)},
      {"heartbeat", n / config.heartbeat_period_s, worstCaseFrameBits(1)},
      {"TPDO2 status", n * config.status_event_rate_hz, worstCaseFrameBits(4)},
      {"SDO", config.sdo_budget_frames_per_s, worstCaseFrameBits(8)},
  };
  for (const BusLoadTerm& t : l.terms) l.bits_per_s += t.bits_per_s();
  l.cycle_bits = worstCaseFrameBits(0) + 2.0 * n * worstCaseFrameBits(8);
  l.load = l.bits_per_s / l.bitrate_bps;
  return l;
}

std::vector<BusLoad> computeBusLoads(const CanConfig& config) {
  std::vector<BusLoad> out;
  for (const BusConfig& b : config.buses) out.push_back(computeBusLoad(b, config));
  return out;
}

std::vector<BusLoad> checkBusLoads(const CanConfig& config) {
  std::vector<BusLoad> loads = computeBusLoads(config);
  std::string refused;
  for (const BusLoad& l : loads) {
    const double cycle_time_s = l.cycle_bits / l.bitrate_bps;
    if (l.load > config.max_bus_load || cycle_time_s > config.control_period_s) {
      char lim[160];
      std::snprintf(lim, sizeof lim, " exceeds the %.0f%% limit (one cycle's SYNC + PDOs take %.0f us of the %.0f us period)", 100.0 * config.max_bus_load,
                    1e6 * cycle_time_s, 1e6 * config.control_period_s);
      refused += (refused.empty() ? "" : "; ") + l.describe() + lim;
    }
  }
  if (!refused.empty()) throw std::invalid_argument("CAN bus load refused: " + refused);
  return loads;
}

}  // namespace walk::can
