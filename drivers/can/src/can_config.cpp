// Loading and checking the robot CAN configuration (can_config.hpp).
#include "walk/can/can_config.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "walk/can/canopen.hpp"

namespace walk::can {

double MotorModelParams::countsPerRad() const { return encoder_counts_per_rev * gear_ratio / (2.0 * M_PI); }
double MotorModelParams::ratedTorqueNm() const { return efficiency * gear_ratio * kt_Nm_per_A * supply_V / resistance_ohm; }

int CanConfig::numJoints() const {
  int n = 0;
  for (const BusConfig& b : buses) n += static_cast<int>(b.joints.size());
  return n;
}

namespace {

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument("CAN configuration: " + where + ": " + what);
}

double positive(const YAML::Node& n, const std::string& key, double fallback, const std::string& where) {
  if (!n || !n[key]) return fallback;
  double v = 0;
  try {
    v = n[key].as<double>();
  } catch (const YAML::Exception&) {
    fail(where + "." + key, "not a number");
  }
  if (!std::isfinite(v) || v <= 0) fail(where + "." + key, "must be > 0 (got " + std::to_string(v) + ")");
  return v;
}

double nonNegative(const YAML::Node& n, const std::string& key, double fallback, const std::string& where) {
  if (!n || !n[key]) return fallback;
  const double v = n[key].as<double>();
  if (!std::isfinite(v) || v < 0) fail(where + "." + key, "must be >= 0 (got " + std::to_string(v) + ")");
  return v;
}

void readMotor(const YAML::Node& n, MotorModelParams& m, const std::string& where) {
  if (!n) return;
  if (!n.IsMap()) fail(where, "must be a map");
  static const std::set<std::string> known = {"gear_ratio", "efficiency", "kt_Nm_per_A", "resistance_ohm", "supply_V", "rotor_inertia_kgm2",
                                              "load_inertia_kgm2", "viscous_Nms_per_rad", "coulomb_Nm", "encoder_counts_per_rev", "current_limit_A", "over_current_time_s"};
  for (const auto& kv : n)
    if (!known.count(kv.first.as<std::string>())) fail(where + "." + kv.first.as<std::string>(), "unknown field");
  m.gear_ratio = positive(n, "gear_ratio", m.gear_ratio, where);
  m.efficiency = positive(n, "efficiency", m.efficiency, where);
  if (m.efficiency > 1.0) fail(where + ".efficiency", "must be <= 1");
  m.kt_Nm_per_A = positive(n, "kt_Nm_per_A", m.kt_Nm_per_A, where);
  m.resistance_ohm = positive(n, "resistance_ohm", m.resistance_ohm, where);
  m.supply_V = positive(n, "supply_V", m.supply_V, where);
  m.rotor_inertia_kgm2 = positive(n, "rotor_inertia_kgm2", m.rotor_inertia_kgm2, where);
  m.load_inertia_kgm2 = nonNegative(n, "load_inertia_kgm2", m.load_inertia_kgm2, where);
  m.viscous_Nms_per_rad = nonNegative(n, "viscous_Nms_per_rad", m.viscous_Nms_per_rad, where);
  m.coulomb_Nm = nonNegative(n, "coulomb_Nm", m.coulomb_Nm, where);
  m.encoder_counts_per_rev = static_cast<int>(positive(n, "encoder_counts_per_rev", m.encoder_counts_per_rev, where));
  m.current_limit_A = positive(n, "current_limit_A", m.current_limit_A, where);
  m.over_current_time_s = positive(n, "over_current_time_s", m.over_current_time_s, where);
}

void readGains(const YAML::Node& n, PidGains& g, const std::string& where) {
  if (!n) return;
  g.kp = nonNegative(n, "kp", g.kp, where);
  g.ki = nonNegative(n, "ki", g.ki, where);
  g.kd = nonNegative(n, "kd", g.kd, where);
}

void readJointDefaults(const YAML::Node& n, JointCanConfig& j, const std::string& where) {
  if (!n) return;
  readMotor(n["motor"], j.motor, where + ".motor");
  readGains(n["gains"], j.gains, where + ".gains");
  j.following_error_rad = positive(n, "following_error_rad", j.following_error_rad, where);
  j.following_error_time_s = positive(n, "following_error_time_s", j.following_error_time_s, where);
  if (n["home_switch_rad"]) j.home_switch_rad = n["home_switch_rad"].as<double>();
}

}  // namespace

CanConfig parseCanConfig(const std::string& yaml_text) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    fail("YAML", e.what());
  }
  if (!root.IsMap()) fail("document", "must be a map");
  CanConfig c;
  if (root["robot"]) c.robot = root["robot"].as<std::string>();
  c.control_period_s = positive(root, "control_period_s", c.control_period_s, "control_period_s");
  if (root["mode"]) {
    const std::string m = root["mode"].as<std::string>();
    if (m == "csp") c.mode = DriveMode::CyclicSyncPosition;
    else if (m == "ip") c.mode = DriveMode::InterpolatedPosition;
    else fail("mode", "'" + m + "' is not csp or ip");
  }
  if (root["ip_buffer_size"]) {
    c.ip_buffer_size = root["ip_buffer_size"].as<int>();
    if (c.ip_buffer_size < 1 || c.ip_buffer_size > 16) fail("ip_buffer_size", "must be 1..16 (got " + std::to_string(c.ip_buffer_size) + ")");
  }
  c.heartbeat_period_s = positive(root, "heartbeat_period_s", c.heartbeat_period_s, "heartbeat_period_s");
  c.heartbeat_timeout_factor = positive(root, "heartbeat_timeout_factor", c.heartbeat_timeout_factor, "heartbeat_timeout_factor");
  c.max_bus_load = positive(root, "max_bus_load", c.max_bus_load, "max_bus_load");
  c.status_event_rate_hz = nonNegative(root, "status_event_rate_hz", c.status_event_rate_hz, "status_event_rate_hz");
  c.sdo_budget_frames_per_s = nonNegative(root, "sdo_budget_frames_per_s", c.sdo_budget_frames_per_s, "sdo_budget_frames_per_s");
  JointCanConfig defaults;
  readJointDefaults(root["defaults"], defaults, "defaults");
  const YAML::Node buses = root["buses"];
  if (!buses || !buses.IsSequence() || buses.size() == 0) fail("buses", "missing or empty list");
  std::set<std::string> bus_names;
  for (std::size_t b = 0; b < buses.size(); ++b) {
    const YAML::Node bn = buses[b];
    const std::string where = "buses[" + std::to_string(b) + "]";
    BusConfig bus;
    if (!bn["name"]) fail(where + ".name", "missing");
    bus.name = bn["name"].as<std::string>();
    if (!bus_names.insert(bus.name).second) fail(where + ".name", "bus '" + bus.name + "' listed twice");
    bus.interface = bn["interface"] ? bn["interface"].as<std::string>() : bus.name;
    bus.bitrate_bps = positive(bn, "bitrate_bps", bus.bitrate_bps, where);
    const YAML::Node joints = bn["joints"];
    if (!joints || !joints.IsSequence() || joints.size() == 0) fail(where + ".joints", "missing or empty list");
    std::set<int> nodes;
    for (std::size_t k = 0; k < joints.size(); ++k) {
      const YAML::Node jn = joints[k];
      const std::string jw = where + ".joints[" + std::to_string(k) + "]";
      JointCanConfig j = defaults;
      if (!jn["joint"]) fail(jw + ".joint", "missing");
      j.joint = jn["joint"].as<std::string>();
      if (!jn["node"]) fail(jw + ".node", "missing (joint " + j.joint + ")");
      j.node = jn["node"].as<int>();
      if (j.node < 1 || j.node > canopen::kMaxNodeId) fail(jw + ".node", "node id " + std::to_string(j.node) + " outside 1..127 (joint " + j.joint + ")");
      if (!nodes.insert(j.node).second) fail(jw + ".node", "node id " + std::to_string(j.node) + " used twice on bus " + bus.name);
      readJointDefaults(jn, j, jw);
      bus.joints.push_back(j);
    }
    c.buses.push_back(std::move(bus));
  }
  return c;
}

CanConfig loadCanConfig(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument("CAN configuration: cannot open " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  try {
    return parseCanConfig(ss.str());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string(e.what()) + " (file " + path + ")");
  }
}

void resolveJoints(CanConfig& config, const Model& model, bool require_all) {
  std::map<int, std::string> owner;
  for (BusConfig& bus : config.buses) {
    for (JointCanConfig& j : bus.joints) {
      const int body = model.jointIndex(j.joint);
      if (body < 1) throw std::invalid_argument("CAN configuration: bus " + bus.name + ": joint '" + j.joint + "' is not a joint of robot " + model.name);
      j.q_index = Model::qIndex(body);
      if (owner.count(j.q_index)) throw std::invalid_argument("CAN configuration: joint '" + j.joint + "' on bus " + bus.name + " and on bus " + owner[j.q_index]);
      owner[j.q_index] = bus.name;
      if (!std::isfinite(model.bodies[static_cast<std::size_t>(body)].limits.q_min_rad) ||
          !std::isfinite(model.bodies[static_cast<std::size_t>(body)].limits.q_max_rad))
        throw std::invalid_argument("CAN configuration: joint '" + j.joint +
                                    "' is continuous (no position limits); the drives' software position limits need them");
      j.q_min_rad = model.bodies[static_cast<std::size_t>(body)].limits.q_min_rad;
      j.q_max_rad = model.bodies[static_cast<std::size_t>(body)].limits.q_max_rad;
    }
  }
  if (require_all) {
    for (int q = 0; q < model.nq(); ++q)
      if (!owner.count(q))
        throw std::invalid_argument("CAN configuration: joint '" + model.bodies[static_cast<std::size_t>(Model::bodyOfQ(q))].joint_name + "' of robot " + model.name + " is on no bus");
  }
}

CanConfig uniformConfig(int n_joints, double rate_hz, double bitrate_bps) {
  CanConfig c;
  c.control_period_s = 1.0 / rate_hz;
  BusConfig bus;
  bus.name = "bus0";
  bus.interface = "can0";
  bus.bitrate_bps = bitrate_bps;
  for (int i = 0; i < n_joints; ++i) {
    JointCanConfig j;
    j.joint = "j" + std::to_string(i);
    j.node = (i % canopen::kMaxNodeId) + 1;
    j.q_index = i;
    bus.joints.push_back(j);
  }
  c.buses.push_back(bus);
  return c;
}

}  // namespace walk::can
