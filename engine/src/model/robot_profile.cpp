#include "walk/model/robot_profile.hpp"

#include <cmath>
#include <filesystem>
#include <set>

#include <yaml-cpp/yaml.h>

#include "walk/model/model.hpp"
#include "walk/model/robot_envelope.hpp"

namespace walk {

namespace {

namespace fs = std::filesystem;

struct Reader {
  std::string file;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw ModelError("robot profile '" + file + "': " + key + ": " + what);
  }

  void rejectUnknown(const YAML::Node& map, const std::string& where, const std::set<std::string>& known) const {
    if (!map.IsMap()) fail(where, "must be a mapping");
    for (const auto& kv : map) {
      const std::string key = kv.first.as<std::string>();
      if (known.count(key) == 0) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        fail(where.empty() ? key : where + "." + key, "unknown key (known: " + list + ")");
      }
    }
  }

  double positive(const YAML::Node& map, const std::string& key, const std::string& where, double fallback) const {
    const YAML::Node v = map[key];
    if (!v) return fallback;
    const std::string name = where.empty() ? key : where + "." + key;
    double x = 0.0;
    try {
      x = v.as<double>();
    } catch (const YAML::Exception&) {
      fail(name, "'" + (v.IsScalar() ? v.Scalar() : std::string("(not a scalar)")) + "' is not a number");
    }
    if (!std::isfinite(x) || !(x > 0.0)) fail(name, "must be a positive number");
    return x;
  }

  bool flag(const YAML::Node& map, const std::string& key, bool fallback, const std::string& where = "") const {
    const YAML::Node v = map[key];
    if (!v) return fallback;
    try {
      return v.as<bool>();
    } catch (const YAML::Exception&) {
      fail(where.empty() ? key : where + "." + key, "must be true or false");
    }
  }
};

}  // namespace

std::string robotProfilePath(const std::string& urdf_path) {
  const fs::path p(urdf_path);
  return (p.parent_path() / (p.stem().string() + ".profile.yaml")).string();
}

RobotEnvelopeProfile loadRobotEnvelope(const std::string& file) {
  RobotEnvelopeProfile e;
  if (file.empty()) return e;
  const Reader r{file};
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& ex) {
    throw ModelError("robot profile '" + file + "': not YAML: " + ex.what());
  }
  const YAML::Node env = root.IsMap() ? root["envelope"] : YAML::Node();
  if (!env) return e;
  r.rejectUnknown(env, "envelope",
                  {"max_step_up_m", "max_step_down_m", "max_ramp_deg", "min_tread_m", "min_overhead_clearance_m",
                   "max_mean_zmp_error_m"});
  e.max_step_up_m = r.positive(env, "max_step_up_m", "envelope", e.max_step_up_m);
  e.max_step_down_m = r.positive(env, "max_step_down_m", "envelope", e.max_step_down_m);
  e.max_ramp_deg = r.positive(env, "max_ramp_deg", "envelope", e.max_ramp_deg);
  if (std::isfinite(e.max_ramp_deg) && !(e.max_ramp_deg < 60.0)) r.fail("envelope.max_ramp_deg", "must be below 60");
  e.min_tread_m = r.positive(env, "min_tread_m", "envelope", e.min_tread_m);
  e.min_overhead_clearance_m = r.positive(env, "min_overhead_clearance_m", "envelope", e.min_overhead_clearance_m);
  e.max_mean_zmp_error_m = r.positive(env, "max_mean_zmp_error_m", "envelope", e.max_mean_zmp_error_m);
  return e;
}

RobotProfile loadRobotProfile(const std::string& urdf_path) {
  RobotProfile profile;
  const std::string file = robotProfilePath(urdf_path);
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return profile;
  const Reader r{file};
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw ModelError("robot profile '" + file + "': not YAML: " + e.what());
  }
  profile.path = file;
  if (root.IsNull()) return profile;
  r.rejectUnknown(root, "",
                  {"hand_frames", "wln_direction_rule", "landing_drift_correction", "heel_lift", "terrain_gait", "request",
                   "cz_grid", "envelope", "toe_overhang", "step_down_edge_margin"});
  if (const YAML::Node hands = root["hand_frames"]) {
    if (!hands.IsSequence()) r.fail("hand_frames", "must be a list of frame names");
    for (const YAML::Node& h : hands) {
      if (!h.IsScalar() || h.Scalar().empty()) r.fail("hand_frames", "every entry must be a frame name");
      profile.hand_frames.push_back(h.Scalar());
    }
  }
  profile.wln_direction_rule = r.flag(root, "wln_direction_rule", profile.wln_direction_rule);
  profile.landing_drift_correction = r.flag(root, "landing_drift_correction", profile.landing_drift_correction);
  if (const YAML::Node heel = root["heel_lift"]) {
    r.rejectUnknown(heel, "heel_lift", {"min_behind_fraction"});
    profile.heel_lift_min_behind_fraction =
        r.positive(heel, "min_behind_fraction", "heel_lift", profile.heel_lift_min_behind_fraction);
  }
  if (const YAML::Node tg = root["terrain_gait"]) {
    r.rejectUnknown(tg, "terrain_gait", {"toe_roll", "angular_momentum_row_on_stairs"});
    profile.toe_roll = r.flag(tg, "toe_roll", profile.toe_roll, "terrain_gait");
    profile.angular_momentum_row_on_stairs =
        r.flag(tg, "angular_momentum_row_on_stairs", profile.angular_momentum_row_on_stairs, "terrain_gait");
  }
  if (const YAML::Node toe = root["toe_overhang"]) {
    r.rejectUnknown(toe, "toe_overhang", {"max_foot_lengths", "min_drop_fraction"});
    profile.toe_overhang_max_foot_lengths =
        r.positive(toe, "max_foot_lengths", "toe_overhang", profile.toe_overhang_max_foot_lengths);
    profile.toe_overhang_min_drop_fraction =
        r.positive(toe, "min_drop_fraction", "toe_overhang", profile.toe_overhang_min_drop_fraction);
    if (std::isfinite(profile.toe_overhang_max_foot_lengths) && !(profile.toe_overhang_max_foot_lengths < 0.5))
      r.fail("toe_overhang.max_foot_lengths", "must be below 0.5 (the sole's centre stays on its support)");
  }
  if (const YAML::Node sd = root["step_down_edge_margin"]) {
    r.rejectUnknown(sd, "step_down_edge_margin", {"min_drop_leg_fraction"});
    profile.step_down_margin_min_drop_leg_fraction = r.positive(
        sd, "min_drop_leg_fraction", "step_down_edge_margin", profile.step_down_margin_min_drop_leg_fraction);
  }
  if (const YAML::Node req = root["request"]) {
    r.rejectUnknown(req, "request",
                    {"step_time_s", "dsp_time_s", "swing_height_m", "initial_dsp_s", "final_dsp_s", "cog_height_m"});
    RobotRequestDefaults& d = profile.request;
    d.step_time_s = r.positive(req, "step_time_s", "request", d.step_time_s);
    d.dsp_time_s = r.positive(req, "dsp_time_s", "request", d.dsp_time_s);
    d.swing_height_m = r.positive(req, "swing_height_m", "request", d.swing_height_m);
    d.initial_dsp_s = r.positive(req, "initial_dsp_s", "request", d.initial_dsp_s);
    d.final_dsp_s = r.positive(req, "final_dsp_s", "request", d.final_dsp_s);
    d.cog_height_m = r.positive(req, "cog_height_m", "request", d.cog_height_m);
    if (std::isfinite(d.step_time_s) && std::isfinite(d.dsp_time_s) && !(d.dsp_time_s < d.step_time_s))
      r.fail("request.dsp_time_s", "must be shorter than step_time_s");
  }
  if (root["envelope"]) (void)loadRobotEnvelope(file);  // checked here, read by gaitLimitsFromModel
  if (const YAML::Node grid = root["cz_grid"]) {
    r.rejectUnknown(grid, "cz_grid", {"step_length_m", "step_height_m", "step_time_s"});
    auto list = [&](const char* key, std::vector<double>& out) {
      const YAML::Node v = grid[key];
      const std::string name = std::string("cz_grid.") + key;
      if (!v || !v.IsSequence() || v.size() == 0) r.fail(name, "must be a non-empty list of positive numbers");
      for (const YAML::Node& x : v) {
        double d = 0.0;
        try {
          d = x.as<double>();
        } catch (const YAML::Exception&) {
          r.fail(name, "every entry must be a number");
        }
        if (!std::isfinite(d) || !(d > 0.0)) r.fail(name, "every entry must be positive");
        out.push_back(d);
      }
    };
    list("step_length_m", profile.cz_grid_step_length_m);
    list("step_height_m", profile.cz_grid_step_height_m);
    list("step_time_s", profile.cz_grid_step_time_s);
  }
  return profile;
}

}  // namespace walk
