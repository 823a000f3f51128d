// Footstep plan YAML parsing with errors naming the step and field (docs/FOOTSTEP_PLAN.md).
#include "walk/gait/footstep_plan.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "walk/terrain/terrain_yaml.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/terrain/yaml_fields.hpp"

namespace walk::gait {

namespace yf = walk::yaml_fields;

PlanError::PlanError(int step_index, const std::string& message)
    : std::runtime_error(message), step(step_index) {}

const char* cogHeightModeName(CogHeightMode mode) {
  switch (mode) {
    case CogHeightMode::constant: return "constant";
    case CogHeightMode::terrain: return "terrain";
    case CogHeightMode::profile: return "profile";
    case CogHeightMode::optimised: return "optimised";
  }
  return "?";
}

StepTiming FootstepPlan::timing(std::size_t i) const {
  const FootstepPlanStep& s = steps.at(i);
  StepTiming t = defaults;
  if (s.step_time_s) t.step_time_s = *s.step_time_s;
  if (s.dsp_time_s) t.dsp_time_s = *s.dsp_time_s;
  if (s.swing_height_m) t.swing_height_m = *s.swing_height_m;
  return t;
}

namespace {

std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// Plan-level errors (step -1) thrown by the field helpers.
struct PlanFieldError : PlanError {
  explicit PlanFieldError(const std::string& m) : PlanError(-1, m) {}
};

void requirePositive(double v, const char* field, const std::string& where, int step) {
  if (!(v > 0.0)) {
    throw PlanError(step, yf::prefixed(where, "field '" + std::string(field) + "' = " +
                                                  num(v) + " must be > 0"));
  }
}

FootPlacement parsePlacement(const YAML::Node& n, const std::string& where) {
  yf::rejectUnknownKeys<PlanFieldError>(n, {"x", "y", "z", "yaw"}, where);
  FootPlacement p;
  p.x_m = yf::requireNumber<PlanFieldError>(n, "x", where);
  p.y_m = yf::requireNumber<PlanFieldError>(n, "y", where);
  p.z_m = yf::requireNumber<PlanFieldError>(n, "z", where);
  p.yaw_rad = yf::requireNumber<PlanFieldError>(n, "yaw", where);
  return p;
}

FootstepPlanStep parseStep(const YAML::Node& n, int i) {
  const std::string where = "step " + std::to_string(i);
  yf::rejectUnknownKeys<PlanFieldError>(
      n, {"side", "x", "y", "z", "yaw", "step_time_s", "dsp_time_s", "swing_height_m", "cog_height_m"},
      where);
  FootstepPlanStep s;
  const std::string side = yf::requireString<PlanFieldError>(n, "side", where);
  if (side == "left") {
    s.side = Side::Left;
  } else if (side == "right") {
    s.side = Side::Right;
  } else {
    throw PlanFieldError(where + ": field 'side' is '" + side + "' (expected left or right)");
  }
  s.placement.x_m = yf::requireNumber<PlanFieldError>(n, "x", where);
  s.placement.y_m = yf::requireNumber<PlanFieldError>(n, "y", where);
  s.placement.z_m = yf::requireNumber<PlanFieldError>(n, "z", where);
  s.placement.yaw_rad = yf::requireNumber<PlanFieldError>(n, "yaw", where);
  auto opt = [&](const char* key, std::optional<double>& out) {
    if (n[key].IsDefined() && !n[key].IsNull()) {
      out = yf::toNumber<PlanFieldError>(n[key], key, where);
      requirePositive(*out, key, where, i);
    }
  };
  opt("step_time_s", s.step_time_s);
  opt("dsp_time_s", s.dsp_time_s);
  opt("swing_height_m", s.swing_height_m);
  opt("cog_height_m", s.cog_height_m);
  return s;
}

CogHeightSpec parseCogHeight(const YAML::Node& n) {
  const std::string where = "cog_height";
  CogHeightSpec c;
  const std::string mode = yf::requireString<PlanFieldError>(n, "mode", where);
  if (mode == "constant") {
    yf::rejectUnknownKeys<PlanFieldError>(n, {"mode", "height_m"}, where);
    c.mode = CogHeightMode::constant;
    c.height_m = yf::requireNumber<PlanFieldError>(n, "height_m", where);
    requirePositive(c.height_m, "height_m", where, -1);
  } else if (mode == "terrain") {
    yf::rejectUnknownKeys<PlanFieldError>(n, {"mode", "height_m", "smoothing_s"}, where);
    c.mode = CogHeightMode::terrain;
    c.height_m = yf::requireNumber<PlanFieldError>(n, "height_m", where);
    requirePositive(c.height_m, "height_m", where, -1);
    c.smoothing_s = yf::optionalNumber<PlanFieldError>(n, "smoothing_s", c.smoothing_s, where);
    requirePositive(c.smoothing_s, "smoothing_s", where, -1);
  } else if (mode == "profile") {
    yf::rejectUnknownKeys<PlanFieldError>(n, {"mode", "points"}, where);
    c.mode = CogHeightMode::profile;
    const YAML::Node pts = yf::requireField<PlanFieldError>(n, "points", where);
    if (!pts.IsSequence() || pts.size() < 1) {
      throw PlanFieldError(where + ": field 'points' must be a list of [t_s, c_z_m] pairs");
    }
    for (std::size_t k = 0; k < pts.size(); ++k) {
      const std::string w = where + " point " + std::to_string(k);
      if (!pts[k].IsSequence() || pts[k].size() != 2) {
        throw PlanFieldError(w + ": expected [t_s, c_z_m]");
      }
      const double t = yf::toNumber<PlanFieldError>(pts[k][0], "t_s", w);
      const double z = yf::toNumber<PlanFieldError>(pts[k][1], "c_z_m", w);
      if (!c.profile.empty() && !(t > c.profile.back().first)) {
        throw PlanFieldError(w + ": t_s = " + num(t) + " must be after the previous point");
      }
      c.profile.emplace_back(t, z);
    }
  } else if (mode == "optimised") {
    yf::rejectUnknownKeys<PlanFieldError>(n, {"mode", "database"}, where);
    c.mode = CogHeightMode::optimised;
    if (n["database"].IsDefined()) c.database = yf::requireString<PlanFieldError>(n, "database", where);
  } else {
    throw PlanFieldError(where + ": unknown mode '" + mode + "' (expected constant, terrain, profile or optimised)");
  }
  return c;
}

FootstepPlan parseDocument(const YAML::Node& doc, const std::string& base_dir) {
  yf::rejectUnknownKeys<PlanFieldError>(
      doc, {"robot", "description", "defaults", "cog_height", "initial", "steps", "terrain", "terrain_file"},
      "plan");
  FootstepPlan plan;
  plan.robot = yf::requireString<PlanFieldError>(doc, "robot", "plan");
  // A path to a URDF is relative to the plan's folder: keep it absolute.
  if (isUrdfPath(plan.robot)) plan.robot = absoluteRobotPath(plan.robot, base_dir);

  const YAML::Node d = yf::requireField<PlanFieldError>(doc, "defaults", "plan");
  yf::rejectUnknownKeys<PlanFieldError>(
      d, {"step_time_s", "dsp_time_s", "swing_height_m", "initial_dsp_s", "final_dsp_s"}, "defaults");
  plan.defaults.step_time_s = yf::requireNumber<PlanFieldError>(d, "step_time_s", "defaults");
  plan.defaults.dsp_time_s = yf::requireNumber<PlanFieldError>(d, "dsp_time_s", "defaults");
  plan.defaults.swing_height_m = yf::requireNumber<PlanFieldError>(d, "swing_height_m", "defaults");
  plan.defaults.initial_dsp_s =
      yf::optionalNumber<PlanFieldError>(d, "initial_dsp_s", plan.defaults.initial_dsp_s, "defaults");
  plan.defaults.final_dsp_s =
      yf::optionalNumber<PlanFieldError>(d, "final_dsp_s", plan.defaults.final_dsp_s, "defaults");
  for (auto [v, name] : {std::pair{plan.defaults.step_time_s, "step_time_s"},
                         {plan.defaults.dsp_time_s, "dsp_time_s"},
                         {plan.defaults.swing_height_m, "swing_height_m"},
                         {plan.defaults.initial_dsp_s, "initial_dsp_s"},
                         {plan.defaults.final_dsp_s, "final_dsp_s"}}) {
    requirePositive(v, name, "defaults", -1);
  }

  plan.cog_height = parseCogHeight(yf::requireField<PlanFieldError>(doc, "cog_height", "plan"));
  if (!plan.cog_height.database.empty() && std::filesystem::path(plan.cog_height.database).is_relative()) {
    plan.cog_height.database = (std::filesystem::path(base_dir) / plan.cog_height.database).lexically_normal().string();
  }

  if (doc["initial"].IsDefined()) {
    const YAML::Node ini = doc["initial"];
    yf::rejectUnknownKeys<PlanFieldError>(ini, {"left", "right"}, "initial");
    plan.initial_left = parsePlacement(yf::requireField<PlanFieldError>(ini, "left", "initial"), "initial left");
    plan.initial_right =
        parsePlacement(yf::requireField<PlanFieldError>(ini, "right", "initial"), "initial right");
  }

  const YAML::Node steps = yf::requireField<PlanFieldError>(doc, "steps", "plan");
  if (!steps.IsSequence() || steps.size() == 0) throw PlanFieldError("plan: 'steps' must be a non-empty list");
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const int si = static_cast<int>(i);
    try {
      plan.steps.push_back(parseStep(steps[i], si));
    } catch (const PlanError& e) {
      throw PlanError(si, e.what());
    }
    const FootstepPlanStep& s = plan.steps.back();
    const StepTiming t = plan.timing(i);
    if (!(t.dsp_time_s < t.step_time_s)) {
      throw PlanError(si, "step " + std::to_string(i) + ": dsp_time_s " + num(t.dsp_time_s) +
                              " s must be shorter than step_time_s " + num(t.step_time_s) + " s");
    }
    if (s.cog_height_m && plan.cog_height.mode != CogHeightMode::terrain) {
      throw PlanError(si, "step " + std::to_string(i) + ": field 'cog_height_m' needs cog_height mode 'terrain' (the plan's is '" +
                              cogHeightModeName(plan.cog_height.mode) + "')");
    }
  }

  const bool has_list = doc["terrain"].IsDefined(), has_file = doc["terrain_file"].IsDefined();
  if (has_list && has_file) throw PlanFieldError("plan: give either 'terrain' or 'terrain_file', not both");
  try {
    if (has_list) terrain::addTerrainObjects(doc["terrain"], plan.terrain);
    if (has_file) {
      std::filesystem::path p = yf::requireString<PlanFieldError>(doc, "terrain_file", "plan");
      if (p.is_relative()) p = std::filesystem::path(base_dir) / p;
      plan.terrain = terrain::loadTerrainFile(p.string());
    }
  } catch (const terrain::TerrainError& e) {
    throw PlanFieldError(e.what());
  }
  return plan;
}

}  // namespace

FootstepPlan parseFootstepPlan(const std::string& yaml_text, const std::string& base_dir) {
  YAML::Node doc;
  try {
    doc = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw PlanError(-1, std::string("plan: YAML syntax error: ") + e.what());
  }
  return parseDocument(doc, base_dir);
}

FootstepPlan loadFootstepPlan(const std::string& path) {
  YAML::Node doc;
  try {
    doc = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw PlanError(-1, path + ": cannot open the footstep plan");
  } catch (const YAML::Exception& e) {
    throw PlanError(-1, path + ": YAML syntax error: " + e.what());
  }
  try {
    return parseDocument(doc, std::filesystem::path(path).parent_path().string());
  } catch (const PlanError& e) {
    throw PlanError(e.step, path + ": " + e.what());
  }
}

}  // namespace walk::gait
