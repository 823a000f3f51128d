// Scenario YAML parsing with errors naming the file, the field and the value (docs/SCENARIOS.md).
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "walk/scenario/scenario.hpp"
#include "walk/model/data_dir.hpp"
#include "walk/terrain/terrain_yaml.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/terrain/yaml_fields.hpp"

namespace walk::scenario {

namespace yf = walk::yaml_fields;
namespace fs = std::filesystem;


namespace {

std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

void requirePositive(double v, const char* field, const std::string& where) {
  if (!(v > 0.0)) throw ScenarioError(where + ": field '" + field + "' = " + num(v) + " must be > 0");
}
void requireNonNegative(double v, const char* field, const std::string& where) {
  if (!(v >= 0.0)) throw ScenarioError(where + ": field '" + field + "' = " + num(v) + " must be >= 0");
}

bool has(const YAML::Node& map, const char* key) {
  const YAML::Node n = map[key];
  return n.IsDefined() && !n.IsNull();
}

bool optionalBool(const YAML::Node& map, const char* key, bool fallback, const std::string& where) {
  if (!has(map, key)) return fallback;
  const YAML::Node n = map[key];
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
    throw ScenarioError(where + ": field '" + key + "' = '" + (n.IsScalar() ? n.Scalar() : std::string("?")) +
                        "' is not true or false");
  }
  return v;
}

StartPose parseStart(const YAML::Node& n, const std::string& where) {
  yf::rejectUnknownKeys<ScenarioError>(n, {"x", "y", "yaw"}, where);
  StartPose s;
  s.x_m = yf::optionalNumber<ScenarioError>(n, "x", 0.0, where);
  s.y_m = yf::optionalNumber<ScenarioError>(n, "y", 0.0, where);
  s.yaw_rad = yf::optionalNumber<ScenarioError>(n, "yaw", 0.0, where);
  return s;
}

Waypoint parseWaypoint(const YAML::Node& n, const std::string& where) {
  yf::rejectUnknownKeys<ScenarioError>(n, {"x", "y", "yaw"}, where);
  Waypoint w;
  w.x_m = yf::requireNumber<ScenarioError>(n, "x", where);
  w.y_m = yf::requireNumber<ScenarioError>(n, "y", where);
  w.yaw_rad = yf::requireNumber<ScenarioError>(n, "yaw", where);
  return w;
}

Route parseRoute(const YAML::Node& n, const std::string& where) {
  yf::rejectUnknownKeys<ScenarioError>(n, {"waypoints", "step_length_m", "back_step_m", "side_step_m",
                                           "turn_step_rad", "foot_separation_m", "face_travel_min_m", "edge_margin_m"},
                                       where);
  Route r;
  const YAML::Node wps = yf::requireField<ScenarioError>(n, "waypoints", where);
  if (!wps.IsSequence() || wps.size() == 0) {
    throw ScenarioError(where + ": field 'waypoints' must be a non-empty list of {x, y, yaw}");
  }
  for (std::size_t i = 0; i < wps.size(); ++i) {
    r.waypoints.push_back(parseWaypoint(wps[i], where + ": waypoint " + std::to_string(i)));
  }
  auto limit = [&](const char* key, double& out) {
    if (!has(n, key)) return;
    out = yf::requireNumber<ScenarioError>(n, key, where);
    requirePositive(out, key, where);
  };
  limit("step_length_m", r.limits.step_length_m);
  limit("back_step_m", r.limits.back_step_m);
  limit("side_step_m", r.limits.side_step_m);
  limit("turn_step_rad", r.limits.turn_step_rad);
  limit("foot_separation_m", r.limits.foot_separation_m);
  r.face_travel_min_m = yf::optionalNumber<ScenarioError>(n, "face_travel_min_m", r.face_travel_min_m, where);
  requireNonNegative(r.face_travel_min_m, "face_travel_min_m", where);
  if (has(n, "edge_margin_m")) {
    r.limits.edge_margin_m = yf::requireNumber<ScenarioError>(n, "edge_margin_m", where);
    requireNonNegative(r.limits.edge_margin_m, "edge_margin_m", where);
  }
  return r;
}

gait::PlanDefaults parseTiming(const YAML::Node& n, const std::string& where, const gait::PlanDefaults& base) {
  yf::rejectUnknownKeys<ScenarioError>(n, {"step_time_s", "dsp_time_s", "swing_height_m", "initial_dsp_s",
                                           "final_dsp_s"},
                                       where);
  gait::PlanDefaults t = base;
  t.step_time_s = yf::optionalNumber<ScenarioError>(n, "step_time_s", t.step_time_s, where);
  t.dsp_time_s = yf::optionalNumber<ScenarioError>(n, "dsp_time_s", t.dsp_time_s, where);
  t.swing_height_m = yf::optionalNumber<ScenarioError>(n, "swing_height_m", t.swing_height_m, where);
  t.initial_dsp_s = yf::optionalNumber<ScenarioError>(n, "initial_dsp_s", t.initial_dsp_s, where);
  t.final_dsp_s = yf::optionalNumber<ScenarioError>(n, "final_dsp_s", t.final_dsp_s, where);
  requirePositive(t.step_time_s, "step_time_s", where);
  requirePositive(t.dsp_time_s, "dsp_time_s", where);
  requirePositive(t.swing_height_m, "swing_height_m", where);
  requirePositive(t.initial_dsp_s, "initial_dsp_s", where);
  requirePositive(t.final_dsp_s, "final_dsp_s", where);
  if (!(t.dsp_time_s < t.step_time_s)) {
    throw ScenarioError(where + ": dsp_time_s " + num(t.dsp_time_s) + " s must be shorter than step_time_s " +
                        num(t.step_time_s) + " s");
  }
  return t;
}

gait::CogHeightSpec parseCogHeight(const YAML::Node& n, const std::string& where) {
  const std::string mode = yf::requireString<ScenarioError>(n, "mode", where);
  gait::CogHeightSpec c;
  if (mode == "constant") {
    yf::rejectUnknownKeys<ScenarioError>(n, {"mode", "height_m"}, where);
    c.mode = gait::CogHeightMode::constant;
  } else if (mode == "terrain") {
    yf::rejectUnknownKeys<ScenarioError>(n, {"mode", "height_m", "smoothing_s"}, where);
    c.mode = gait::CogHeightMode::terrain;
    c.smoothing_s = yf::optionalNumber<ScenarioError>(n, "smoothing_s", c.smoothing_s, where);
    requirePositive(c.smoothing_s, "smoothing_s", where);
  } else if (mode == "optimised") {
    // A request resolved from the COG-height database when the run builds the gait
    // (cog_opt::resolveOptimisedHeight); no height_m.
    yf::rejectUnknownKeys<ScenarioError>(n, {"mode", "database"}, where);
    c.mode = gait::CogHeightMode::optimised;
    if (n["database"].IsDefined()) c.database = yf::requireString<ScenarioError>(n, "database", where);
    return c;
  } else {
    throw ScenarioError(where + ": field 'mode' = '" + mode +
                        "' is not a scenario COG-height mode (expected constant, terrain or optimised; a profile "
                        "belongs in a footstep plan, the sine of (4-59) in height_sweep)");
  }
  c.height_m = yf::requireNumber<ScenarioError>(n, "height_m", where);
  requirePositive(c.height_m, "height_m", where);
  return c;
}

HeightSweep parseHeightSweep(const YAML::Node& n, const std::string& where) {
  yf::rejectUnknownKeys<ScenarioError>(n, {"mean_height_m", "amplitude_m", "max_accel_mps2", "omega_rad_s",
                                           "start_s"},
                                       where);
  HeightSweep h;
  h.mean_height_m = yf::requireNumber<ScenarioError>(n, "mean_height_m", where);
  h.amplitude_m = yf::requireNumber<ScenarioError>(n, "amplitude_m", where);
  requirePositive(h.mean_height_m, "mean_height_m", where);
  requirePositive(h.amplitude_m, "amplitude_m", where);
  const bool by_accel = has(n, "max_accel_mps2"), by_omega = has(n, "omega_rad_s");
  if (by_accel == by_omega) throw ScenarioError(where + ": give exactly one of 'max_accel_mps2' and 'omega_rad_s'");
  if (by_accel) {
    h.max_accel_mps2 = yf::requireNumber<ScenarioError>(n, "max_accel_mps2", where);
    requirePositive(h.max_accel_mps2, "max_accel_mps2", where);
  } else {
    const double w = yf::requireNumber<ScenarioError>(n, "omega_rad_s", where);
    requirePositive(w, "omega_rad_s", where);
    h.max_accel_mps2 = h.amplitude_m * w * w;
  }
  h.start_s = yf::optionalNumber<ScenarioError>(n, "start_s", -1.0, where);
  if (h.amplitude_m >= h.mean_height_m) {
    throw ScenarioError(where + ": amplitude_m " + num(h.amplitude_m) + " m must be below mean_height_m " +
                        num(h.mean_height_m) + " m");
  }
  return h;
}

ControllerSettings parseController(const YAML::Node& n, const std::string& where) {
  yf::rejectUnknownKeys<ScenarioError>(n, {"zmp_feedback", "stabiliser", "pattern", "angular_momentum_task", "stairs_posture", "gait"},
                                       where);
  ControllerSettings c;
  c.zmp_feedback = optionalBool(n, "zmp_feedback", c.zmp_feedback, where);
  c.stabiliser = optionalBool(n, "stabiliser", c.stabiliser, where);
  if (has(n, "angular_momentum_task")) c.angular_momentum_task = optionalBool(n, "angular_momentum_task", true, where);
  if (has(n, "stairs_posture")) c.stairs_posture = optionalBool(n, "stairs_posture", false, where);
  if (c.stairs_posture.value_or(false) && c.angular_momentum_task.value_or(false) && has(n, "angular_momentum_task"))
    throw ScenarioError(where + ": 'stairs_posture: true' needs 'angular_momentum_task: false' (the stairs posture plans without the L_z row)");
  if (has(n, "gait")) {
    const std::string g = yf::requireString<ScenarioError>(n, "gait", where);
    if (g == "closed_loop") {
      c.gait = ClosedLoopGait::closed_loop;
    } else if (g == "toe_roll_stairs") {
      c.gait = ClosedLoopGait::toe_roll_stairs;
    } else {
      throw ScenarioError(where + ": field 'gait' is '" + g + "', expected 'closed_loop' or 'toe_roll_stairs'");
    }
  }
  if (has(n, "pattern")) {
    const std::string p = yf::requireString<ScenarioError>(n, "pattern", where);
    if (p == "lqsi") {
      c.pattern = PatternGenerator::lqsi;
    } else if (p == "preview") {
      c.pattern = PatternGenerator::preview;
    } else {
      throw ScenarioError(where + ": field 'pattern' = '" + p + "' is not lqsi or preview");
    }
  }
  return c;
}

SimSettings parseSim(const YAML::Node& n, const std::string& where) {
  yf::rejectUnknownKeys<ScenarioError>(n, {"physics_dt_s", "control_period_s", "force_noise_N", "torque_noise_Nm",
                                           "ft_cutoff_hz", "sensor_seed", "settle_s", "friction", "motor_gain_scale",
                                           "motor_delay_s", "encoder_bias_rad", "force_bias_N", "torque_bias_Nm",
                                           "gyro_bias_rad_s", "accel_bias_m_s2", "imu_tilt_bias_rad"},
                                       where);
  SimSettings s;
  s.physics_dt_s = yf::optionalNumber<ScenarioError>(n, "physics_dt_s", s.physics_dt_s, where);
  s.control_period_s = yf::optionalNumber<ScenarioError>(n, "control_period_s", s.control_period_s, where);
  s.force_noise_N = yf::optionalNumber<ScenarioError>(n, "force_noise_N", s.force_noise_N, where);
  s.torque_noise_Nm = yf::optionalNumber<ScenarioError>(n, "torque_noise_Nm", s.torque_noise_Nm, where);
  s.ft_cutoff_hz = yf::optionalNumber<ScenarioError>(n, "ft_cutoff_hz", s.ft_cutoff_hz, where);
  s.settle_s = yf::optionalNumber<ScenarioError>(n, "settle_s", s.settle_s, where);
  s.friction = yf::optionalNumber<ScenarioError>(n, "friction", s.friction, where);
  s.motor_gain_scale = yf::optionalNumber<ScenarioError>(n, "motor_gain_scale", s.motor_gain_scale, where);
  requirePositive(s.friction, "friction", where);
  requirePositive(s.motor_gain_scale, "motor_gain_scale", where);
  s.motor_delay_s = yf::optionalNumber<ScenarioError>(n, "motor_delay_s", s.motor_delay_s, where);
  requireNonNegative(s.motor_delay_s, "motor_delay_s", where);
  if (has(n, "encoder_bias_rad")) {
    const YAML::Node b = n["encoder_bias_rad"];
    if (!b.IsSequence() || b.size() == 0)
      throw ScenarioError(where + ": field 'encoder_bias_rad' must be a list of numbers (one per joint)");
    s.encoder_bias_rad.resize(static_cast<Eigen::Index>(b.size()));
    for (std::size_t i = 0; i < b.size(); ++i)
      s.encoder_bias_rad[static_cast<Eigen::Index>(i)] =
          yf::toNumber<ScenarioError>(b[i], "encoder_bias_rad[" + std::to_string(i) + "]", where);
  }
  for (const char* key : {"force_bias_N", "torque_bias_Nm"}) {
    if (!has(n, key)) continue;
    const YAML::Node b = n[key];
    const std::string w = where + ": " + key;
    yf::rejectUnknownKeys<ScenarioError>(b, {"left", "right"}, w);
    auto& v = std::string(key) == "force_bias_N" ? s.force_bias_N : s.torque_bias_Nm;
    if (has(b, "left")) v[0] = yf::requireVector<ScenarioError, Eigen::Vector3d>(b, "left", w);
    if (has(b, "right")) v[1] = yf::requireVector<ScenarioError, Eigen::Vector3d>(b, "right", w);
  }
  if (has(n, "gyro_bias_rad_s")) s.gyro_bias_rad_s = yf::requireVector<ScenarioError, Eigen::Vector3d>(n, "gyro_bias_rad_s", where);
  if (has(n, "accel_bias_m_s2")) s.accel_bias_m_s2 = yf::requireVector<ScenarioError, Eigen::Vector3d>(n, "accel_bias_m_s2", where);
  if (has(n, "imu_tilt_bias_rad"))
    s.imu_tilt_bias_rad = yf::requireVector<ScenarioError, Eigen::Vector3d>(n, "imu_tilt_bias_rad", where);
  const double seed = yf::optionalNumber<ScenarioError>(n, "sensor_seed", s.sensor_seed, where);
  requirePositive(s.physics_dt_s, "physics_dt_s", where);
  requirePositive(s.control_period_s, "control_period_s", where);
  requireNonNegative(s.force_noise_N, "force_noise_N", where);
  requireNonNegative(s.torque_noise_Nm, "torque_noise_Nm", where);
  requireNonNegative(s.ft_cutoff_hz, "ft_cutoff_hz", where);
  requireNonNegative(s.settle_s, "settle_s", where);
  requireNonNegative(seed, "sensor_seed", where);
  s.sensor_seed = static_cast<unsigned>(seed);
  const double ratio = s.control_period_s / s.physics_dt_s;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio) {
    throw ScenarioError(where + ": control_period_s " + num(s.control_period_s) +
                        " s is not a whole number of physics_dt_s " + num(s.physics_dt_s) + " s");
  }
  const double delay_steps = s.motor_delay_s / s.physics_dt_s;
  if (std::abs(delay_steps - std::round(delay_steps)) > 1e-6)
    throw ScenarioError(where + ": motor_delay_s " + num(s.motor_delay_s) + " s is not a whole number of physics_dt_s " +
                        num(s.physics_dt_s) + " s");
  return s;
}

gait::GaitLimitFactors parseGaitLimits(const YAML::Node& n, const std::string& where) {
  yf::rejectUnknownKeys<ScenarioError>(n, {"reject_leg_extension_fraction", "max_leg_extension_fraction"}, where);
  gait::GaitLimitFactors f;
  f.reject_leg_extension_fraction =
      yf::optionalNumber<ScenarioError>(n, "reject_leg_extension_fraction", f.reject_leg_extension_fraction, where);
  f.max_leg_extension_fraction =
      yf::optionalNumber<ScenarioError>(n, "max_leg_extension_fraction", f.max_leg_extension_fraction, where);
  for (auto [v, name] : {std::pair{f.reject_leg_extension_fraction, "reject_leg_extension_fraction"},
                         {f.max_leg_extension_fraction, "max_leg_extension_fraction"}}) {
    if (!(v > 0.5 && v <= 1.0)) throw ScenarioError(where + ": field '" + name + "' = " + num(v) + " must be in (0.5, 1]");
  }
  return f;
}

EnvelopeOverride parseEnvelope(const YAML::Node& n, const std::string& where) {
  yf::rejectUnknownKeys<ScenarioError>(n, {"max_step_up_m", "max_step_down_m", "max_ramp_deg", "min_tread_m",
                                           "min_overhead_clearance_m", "max_mean_zmp_error_m"},
                                       where);
  EnvelopeOverride e;
  for (auto [field, name] : {std::pair{&e.max_step_up_m, "max_step_up_m"}, {&e.max_step_down_m, "max_step_down_m"},
                             {&e.max_ramp_deg, "max_ramp_deg"}, {&e.min_tread_m, "min_tread_m"},
                             {&e.min_overhead_clearance_m, "min_overhead_clearance_m"},
                             {&e.max_mean_zmp_error_m, "max_mean_zmp_error_m"}}) {
    if (!has(n, name)) continue;
    *field = yf::requireNumber<ScenarioError>(n, name, where);
    requirePositive(*field, name, where);
  }
  return e;
}

MassError parseMassError(const YAML::Node& n, const std::string& where) {
  yf::rejectUnknownKeys<ScenarioError>(n, {"fraction", "seed"}, where);
  MassError m;
  m.fraction = yf::requireNumber<ScenarioError>(n, "fraction", where);
  if (!(m.fraction >= 0.0 && m.fraction < 1.0)) {
    throw ScenarioError(where + ": field 'fraction' = " + num(m.fraction) + " must be in [0, 1)");
  }
  const double seed = yf::optionalNumber<ScenarioError>(n, "seed", 1.0, where);
  requireNonNegative(seed, "seed", where);
  m.seed = static_cast<unsigned>(seed);
  return m;
}

Expectations parseExpect(const YAML::Node& n, const std::string& where) {
  yf::rejectUnknownKeys<ScenarioError>(n, {"goal", "goal_tolerance_m", "no_fall", "complete",
                                           "max_mean_zmp_error_m", "max_zmp_error_m"},
                                       where);
  Expectations e;
  if (has(n, "goal")) {
    const YAML::Node g = n["goal"];
    const std::string gw = where + ": goal";
    yf::rejectUnknownKeys<ScenarioError>(g, {"x", "y", "yaw"}, gw);
    Waypoint w;
    w.x_m = yf::requireNumber<ScenarioError>(g, "x", gw);
    w.y_m = yf::requireNumber<ScenarioError>(g, "y", gw);
    w.yaw_rad = yf::optionalNumber<ScenarioError>(g, "yaw", 0.0, gw);
    e.goal = w;
  }
  e.goal_tolerance_m = yf::optionalNumber<ScenarioError>(n, "goal_tolerance_m", e.goal_tolerance_m, where);
  requirePositive(e.goal_tolerance_m, "goal_tolerance_m", where);
  e.no_fall = optionalBool(n, "no_fall", e.no_fall, where);
  e.complete = optionalBool(n, "complete", e.complete, where);
  if (has(n, "max_mean_zmp_error_m")) {
    e.max_mean_zmp_error_m = yf::requireNumber<ScenarioError>(n, "max_mean_zmp_error_m", where);
    requirePositive(*e.max_mean_zmp_error_m, "max_mean_zmp_error_m", where);
  }
  if (has(n, "max_zmp_error_m")) {
    e.max_zmp_error_m = yf::requireNumber<ScenarioError>(n, "max_zmp_error_m", where);
    requirePositive(*e.max_zmp_error_m, "max_zmp_error_m", where);
  }
  return e;
}

// A footstep plan node (inline) or file, robot checked against the scenario's.
gait::FootstepPlan parsePlan(const YAML::Node& doc, const std::string& robot, const std::string& where,
                             const std::string& base_dir) {
  gait::FootstepPlan plan;
  if (has(doc, "plan_file")) {
    const std::string rel = yf::requireString<ScenarioError>(doc, "plan_file", where);
    const fs::path path = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(base_dir) / rel;
    try {
      plan = gait::loadFootstepPlan(path.string());
    } catch (const gait::PlanError& e) {
      throw ScenarioError(where + ": plan_file '" + rel + "': " + e.what());
    }
  } else {
    YAML::Node node = YAML::Clone(doc["plan"]);
    if (!node.IsMap()) throw ScenarioError(where + ": field 'plan' must be a footstep plan (a map)");
    if (!has(node, "robot")) node["robot"] = robot;
    YAML::Emitter out;
    out << node;
    try {
      plan = gait::parseFootstepPlan(out.c_str(), base_dir);
    } catch (const gait::PlanError& e) {
      throw ScenarioError(where + ": plan: " + e.what());
    } catch (const terrain::TerrainError& e) {
      throw ScenarioError(where + ": plan: " + e.what());
    }
  }
  if (plan.robot != robot) {
    throw ScenarioError(where + ": the footstep plan is for robot '" + plan.robot + "' but the scenario's robot is '" +
                        robot + "'");
  }
  return plan;
}

Scenario parseDocument(const YAML::Node& doc, const std::string& where, const std::string& base_dir) {
  if (!doc.IsMap()) throw ScenarioError(where + ": expected a scenario (a map of fields)");
  yf::rejectUnknownKeys<ScenarioError>(doc, {"name", "description", "robot", "terrain", "terrain_file", "start",
                                             "plan", "plan_file", "route", "timing", "cog_height", "height_sweep", "gait_limits", "envelope",
                                             "controller", "sim", "mass_error", "expect", "joint_velocity_limits"},
                                       where);
  Scenario s;
  s.source = where;
  if (has(doc, "name")) s.name = yf::requireString<ScenarioError>(doc, "name", where);
  if (has(doc, "description")) s.description = yf::requireString<ScenarioError>(doc, "description", where);
  s.robot = yf::requireString<ScenarioError>(doc, "robot", where);
  if (s.robot.empty()) throw ScenarioError(where + ": field 'robot' is empty");
  // A path to a URDF is relative to the scenario's folder: keep it absolute.
  if (isUrdfPath(s.robot)) s.robot = absoluteRobotPath(s.robot, base_dir);

  const bool has_terrain = has(doc, "terrain"), has_terrain_file = has(doc, "terrain_file");
  if (has_terrain && has_terrain_file) throw ScenarioError(where + ": give either 'terrain' or 'terrain_file', not both");
  try {
    if (has_terrain) {
      const YAML::Node list = doc["terrain"];
      if (!list.IsSequence()) throw ScenarioError(where + ": field 'terrain' must be a list of objects");
      terrain::addTerrainObjects(list, s.terrain);
    } else if (has_terrain_file) {
      const std::string rel = yf::requireString<ScenarioError>(doc, "terrain_file", where);
      const fs::path path = fs::path(rel).is_absolute() ? fs::path(rel) : fs::path(base_dir) / rel;
      s.terrain = terrain::loadTerrainFile(path.string());
    }
  } catch (const terrain::TerrainError& e) {
    throw ScenarioError(where + ": terrain: " + e.what());
  }

  const int sources = int(has(doc, "plan")) + int(has(doc, "plan_file")) + int(has(doc, "route"));
  if (sources != 1) {
    throw ScenarioError(where + ": give exactly one of 'plan', 'plan_file' and 'route' (found " +
                        std::to_string(sources) + ")");
  }
  if (has(doc, "start")) {
    s.start = parseStart(doc["start"], where + ": start");
    s.start_given = true;
  }
  if (has(doc, "route")) {
    s.route = parseRoute(doc["route"], where + ": route");
  } else {
    s.plan = parsePlan(doc, s.robot, where, base_dir);
    if (has_terrain || has_terrain_file) s.plan->terrain = s.terrain;
    else s.terrain = s.plan->terrain;
  }
  if (has(doc, "timing")) {
    const YAML::Node t = doc["timing"];
    if (s.route) {
      for (const char* key : {"step_time_s", "dsp_time_s", "swing_height_m"}) {
        yf::requireField<ScenarioError>(t, key, where + ": timing");
      }
    }
    s.timing = parseTiming(t, where + ": timing", s.plan ? s.plan->defaults : gait::PlanDefaults{});
  }
  if (has(doc, "cog_height")) s.cog_height = parseCogHeight(doc["cog_height"], where + ": cog_height");
  if (s.cog_height && !s.cog_height->database.empty() && std::filesystem::path(s.cog_height->database).is_relative()) {
    s.cog_height->database = (std::filesystem::path(base_dir) / s.cog_height->database).lexically_normal().string();
  }
  if (has(doc, "height_sweep")) s.height_sweep = parseHeightSweep(doc["height_sweep"], where + ": height_sweep");
  if (has(doc, "joint_velocity_limits")) {
    const std::string v = yf::requireString<ScenarioError>(doc, "joint_velocity_limits", where);
    if (v == "retime") s.joint_velocity_limits = JointVelocityLimits::retime;
    else if (v == "report") s.joint_velocity_limits = JointVelocityLimits::report;
    else throw ScenarioError(where + ": joint_velocity_limits: '" + v + "': expected retime or report");
  }
  if (has(doc, "controller")) s.controller = parseController(doc["controller"], where + ": controller");
  if (has(doc, "sim")) s.sim = parseSim(doc["sim"], where + ": sim");
  if (has(doc, "mass_error")) s.mass_error = parseMassError(doc["mass_error"], where + ": mass_error");
  if (has(doc, "gait_limits")) {
    s.limit_factors = parseGaitLimits(doc["gait_limits"], where + ": gait_limits");
    s.limit_factors_given = true;
  }
  if (has(doc, "envelope")) {
    s.envelope = parseEnvelope(doc["envelope"], where + ": envelope");
    s.envelope_given = true;
  }
  if (has(doc, "expect")) s.expect = parseExpect(doc["expect"], where + ": expect");

  // Apply the overrides to the plan so that the plan is what will be walked.
  if (s.plan) {
    if (s.timing) s.plan->defaults = *s.timing;
    if (s.cog_height) s.plan->cog_height = *s.cog_height;
    if (!s.start_given && s.plan->initial_left && s.plan->initial_right) {
      const auto& l = *s.plan->initial_left;
      const auto& r = *s.plan->initial_right;
      s.start.x_m = 0.5 * (l.x_m + r.x_m);
      s.start.y_m = 0.5 * (l.y_m + r.y_m);
      s.start.yaw_rad = std::atan2(std::sin(l.yaw_rad) + std::sin(r.yaw_rad), std::cos(l.yaw_rad) + std::cos(r.yaw_rad));
    }
  }
  return s;
}

}  // namespace

Scenario parseScenario(const std::string& yaml_text, const std::string& where, const std::string& base_dir) {
  YAML::Node doc;
  try {
    doc = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(where + ": YAML syntax error: " + e.what());
  }
  Scenario s = parseDocument(doc, where, base_dir);
  if (s.name.empty()) s.name = "inline";
  return s;
}

Scenario loadScenario(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ScenarioError(path + ": cannot open the scenario file");
  std::stringstream text;
  text << in.rdbuf();
  Scenario s = parseScenario(text.str(), path, fs::path(path).parent_path().string());
  if (s.name.empty() || s.name == "inline") s.name = fs::path(path).stem().string();
  return s;
}

std::vector<std::string> listScenarioFiles(const std::string& dir) {
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file() && entry.path().extension() == ".yaml") files.push_back(entry.path().string());
  }
  if (ec) throw ScenarioError(dir + ": cannot list the scenario folder: " + ec.message());
  std::sort(files.begin(), files.end());
  return files;
}

std::string scenarioDir() { return dataDir() + "/scenarios"; }

gait::CogHeightSpec heightSweepProfile(const HeightSweep& h, double walk_start_s, double walk_end_s,
                                       double ground_z_m) {
  if (!(h.amplitude_m > 0.0) || !(h.max_accel_mps2 > 0.0) || !(h.mean_height_m > h.amplitude_m)) {
    throw ScenarioError("height_sweep: mean_height_m > amplitude_m > 0 and max_accel_mps2 > 0 are required (got " +
                        num(h.mean_height_m) + ", " + num(h.amplitude_m) + ", " + num(h.max_accel_mps2) + ")");
  }
  if (!(walk_end_s > walk_start_s)) {
    throw ScenarioError("height_sweep: the walk's end " + num(walk_end_s) + " s is not after its start " +
                        num(walk_start_s) + " s");
  }
  constexpr double kBlendMaxSecondDerivative = 9.372;  // max |s''| of 126t^5 - 420t^6 + 540t^7 - 315t^8 + 70t^9
  // Duration of a blend over a height change dz whose largest |c_z''| is max_accel: dz s''/D^2.
  const double d_half = std::sqrt(2.0 * h.amplitude_m * kBlendMaxSecondDerivative / h.max_accel_mps2);
  const double d_quarter = std::sqrt(h.amplitude_m * kBlendMaxSecondDerivative / h.max_accel_mps2);
  const double h0 = ground_z_m + h.mean_height_m;
  gait::CogHeightSpec spec;
  spec.mode = gait::CogHeightMode::profile;
  double t = h.start_s >= 0.0 ? h.start_s : walk_start_s;
  spec.profile.emplace_back(t, h0);
  t += d_quarter;
  double sign = 1.0;
  spec.profile.emplace_back(t, h0 + h.amplitude_m);
  // Full swings while the last quarter back to h0 still ends within the walk.
  while (t + d_half + d_quarter <= walk_end_s) {
    t += d_half;
    sign = -sign;
    spec.profile.emplace_back(t, h0 + sign * h.amplitude_m);
  }
  spec.profile.emplace_back(t + d_quarter, h0);
  return spec;
}

}  // namespace walk::scenario
