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
double MotorModelParams::driveInertiaKgm2() const { return gear_ratio * gear_ratio * rotor_inertia_kgm2 + load_inertia_kgm2; }

PidGains gainsFromInertia(const GainTuning& t, double J) {
  const double w = 2.0 * M_PI * t.bandwidth_hz;
  PidGains g;
  g.kp = J * w * w;
  g.kd = 2.0 * t.damping_ratio * J * w;
  g.ki = t.integral_ratio * g.kp * w;
  if (!(g.kd * g.kp >= 2.0 * J * g.ki)) g.ki = 0.0;  // Routh kd kp > J ki, with a margin of 2
  return g;
}

double subtreeInertiaAboutAxis(const Model& model, int body) {
  // Poses of the subtree's bodies in the frame of `body` at q = 0 (preorder: parents first).
  const int end = model.subtree_end[static_cast<std::size_t>(body)];
  std::vector<Pose> X(static_cast<std::size_t>(end - body));
  const Eigen::Vector3d a = model.bodies[static_cast<std::size_t>(body)].axis_B;
  double I = 0.0;
  for (int c = body; c < end; ++c) {
    const Body& bc = model.bodies[static_cast<std::size_t>(c)];
    Pose& Xc = X[static_cast<std::size_t>(c - body)];
    if (c != body) Xc = X[static_cast<std::size_t>(bc.parent - body)] * bc.X_PJ;
    const Eigen::Vector3d p = Xc * bc.p_BCom;
    const Eigen::Vector3d r = p - a * a.dot(p);  // from the axis (through the joint origin)
    I += a.dot(Xc.R * bc.I_Com_B * Xc.R.transpose() * a) + bc.mass_kg * r.squaredNorm();
  }
  return I;
}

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

void readGains(const YAML::Node& n, PidGains& g, GainTuning& t, const std::string& where) {
  if (!n) return;
  if (!n.IsMap()) fail(where, "must be a map");
  static const std::set<std::string> known = {"kp", "ki", "kd", "bandwidth_hz", "damping_ratio", "integral_ratio"};
  for (const auto& kv : n)
    if (!known.count(kv.first.as<std::string>())) fail(where + "." + kv.first.as<std::string>(), "unknown field");
  const bool explicit_gains = n["kp"] || n["ki"] || n["kd"];
  const bool tuned = n["bandwidth_hz"] || n["damping_ratio"] || n["integral_ratio"];
  if (explicit_gains && tuned) fail(where, "give kp, ki, kd or bandwidth_hz, damping_ratio, integral_ratio, not both");
  if (tuned) {
    t.from_inertia = true;
    t.bandwidth_hz = positive(n, "bandwidth_hz", t.bandwidth_hz, where);
    t.damping_ratio = positive(n, "damping_ratio", t.damping_ratio, where);
    t.integral_ratio = nonNegative(n, "integral_ratio", t.integral_ratio, where);
    return;
  }
  t.from_inertia = false;
  g.kp = nonNegative(n, "kp", g.kp, where);
  g.ki = nonNegative(n, "ki", g.ki, where);
  g.kd = nonNegative(n, "kd", g.kd, where);
}

void readJointDefaults(const YAML::Node& n, JointCanConfig& j, const std::string& where) {
  if (!n) return;
  readMotor(n["motor"], j.motor, where + ".motor");
  readGains(n["gains"], j.gains, j.tuning, where + ".gains");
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
  if (root["csp_interpolation"]) {
    const std::string m = root["csp_interpolation"].as<std::string>();
    if (m == "cubic") c.interpolation = CspInterpolation::Cubic;
    else if (m == "linear") c.interpolation = CspInterpolation::Linear;
    else fail("csp_interpolation", "'" + m + "' is not cubic or linear");
  }
  if (root["command_gains"]) {
    try {
      c.command_gains = root["command_gains"].as<bool>();
    } catch (const YAML::Exception&) {
      fail("command_gains", "not true or false");
    }
  }
  if (root["ip_buffer_size"]) {
    c.ip_buffer_size = root["ip_buffer_size"].as<int>();
    if (c.ip_buffer_size < 1 || c.ip_buffer_size > 16) fail("ip_buffer_size", "must be 1..16 (got " + std::to_string(c.ip_buffer_size) + ")");
  }
  if (root["plant_solver_iterations"]) {
    try {
      c.plant_solver_iterations = root["plant_solver_iterations"].as<int>();
    } catch (const YAML::Exception&) {
      fail("plant_solver_iterations", "not an integer");
    }
    if (c.plant_solver_iterations < 1 || c.plant_solver_iterations > 1000)
      fail("plant_solver_iterations", "must be 1..1000 (got " + std::to_string(c.plant_solver_iterations) + ")");
  }
  c.heartbeat_period_s = positive(root, "heartbeat_period_s", c.heartbeat_period_s, "heartbeat_period_s");
  c.heartbeat_timeout_factor = positive(root, "heartbeat_timeout_factor", c.heartbeat_timeout_factor, "heartbeat_timeout_factor");
  c.max_bus_load = positive(root, "max_bus_load", c.max_bus_load, "max_bus_load");
  c.status_event_rate_hz = nonNegative(root, "status_event_rate_hz", c.status_event_rate_hz, "status_event_rate_hz");
  c.sdo_budget_frames_per_s = nonNegative(root, "sdo_budget_frames_per_s", c.sdo_budget_frames_per_s, "sdo_budget_frames_per_s");
  if (const YAML::Node lg = root["log"]) {
    if (!lg.IsMap()) fail("log", "must be a map");
    static const std::set<std::string> known = {"max_file_bytes", "max_file_s", "keep_files", "only_while_walking"};
    for (const auto& kv : lg)
      if (!known.count(kv.first.as<std::string>())) fail("log." + kv.first.as<std::string>(), "unknown field");
    c.log.max_file_bytes = static_cast<std::uint64_t>(nonNegative(lg, "max_file_bytes", 0.0, "log"));
    c.log.max_file_s = nonNegative(lg, "max_file_s", 0.0, "log");
    c.log.keep_files = static_cast<int>(nonNegative(lg, "keep_files", c.log.keep_files, "log"));
    if (lg["only_while_walking"]) {
      try {
        c.log.only_while_walking = lg["only_while_walking"].as<bool>();
      } catch (const YAML::Exception&) {
        fail("log.only_while_walking", "not true or false");
      }
    }
    if (c.log.max_file_bytes > 0 && c.log.max_file_bytes < 1024) fail("log.max_file_bytes", "must be 0 (no limit) or >= 1024");
  }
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
      j.link_inertia_kgm2 = subtreeInertiaAboutAxis(model, body);
      if (j.tuning.from_inertia) j.gains = gainsFromInertia(j.tuning, j.motor.driveInertiaKgm2() + j.link_inertia_kgm2);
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
