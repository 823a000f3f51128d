#include "walk/server/session_scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "walk/cog_opt/optimised_plan.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/model/urdf_loader.hpp"

namespace walk::server {
namespace fs = std::filesystem;
namespace {

bool isFootstepPlan(const std::string& text) {
  try {
    const YAML::Node doc = YAML::Load(text);
    return doc.IsMap() && doc["steps"] && !doc["plan"] && !doc["plan_file"] && !doc["route"];
  } catch (const YAML::Exception&) {
    return false;
  }
}

scenario::Scenario parse(const std::string& name, const std::string& text, const std::string& where,
                         const std::string& base_dir, const std::string& model_name) {
  scenario::Scenario s;
  if (isFootstepPlan(text)) {
    gait::FootstepPlan plan = gait::parseFootstepPlan(text, base_dir);
    s.robot = plan.robot.empty() ? model_name : plan.robot;
    s.terrain = plan.terrain;
    s.plan = std::move(plan);
    s.source = where;
  } else {
    s = scenario::parseScenario(text, where, base_dir);
  }
  if (s.name.empty()) s.name = name;
  // A robot given as a URDF path is this server's when that URDF's <robot name> is the model's.
  if (s.robot != model_name && isUrdfPath(s.robot) && loadRobot(s.robot).name == model_name) s.robot = model_name;
  if (s.robot != model_name)
    throw std::runtime_error(where + ": robot is '" + s.robot + "' but this server holds the '" + model_name + "' robot");
  // A plan asking for optimised COG height gets its profile from the database now (as
  // ScenarioRun does), so the session sees a profile plan; errors name the file.
  if (s.plan && s.plan->cog_height.mode == gait::CogHeightMode::optimised) {
    try {
      if (s.plan->robot.empty()) s.plan->robot = s.robot;
      s.plan = cog_opt::resolveOptimisedHeight(*s.plan, gait::gaitLimitsFromModel(loadRobot(s.robot)));
    } catch (const gait::PlanError& e) {
      throw std::runtime_error(where + ": " + e.what());
    }
    // The session takes its start posture and its requests' nominal height from the scenario's
    // cog_height when the plan's is a profile (session.cpp); give it the profile's first c_z
    // (above the initial ground, as resolveOptimisedHeight measures it) so that the robot starts
    // at the height the walk begins with.
    const auto& p = *s.plan;
    const double ground = 0.5 * ((p.initial_left ? p.initial_left->z_m : 0.0) + (p.initial_right ? p.initial_right->z_m : 0.0));
    gait::CogHeightSpec nominal;
    nominal.mode = gait::CogHeightMode::constant;
    nominal.height_m = p.cog_height.profile.front().second - ground;
    s.cog_height = nominal;
  } else if (s.cog_height && s.cog_height->mode == gait::CogHeightMode::optimised) {
    throw std::runtime_error(where + ": cog_height mode 'optimised' needs a footstep plan here (the session's requests "
                                     "take a nominal height_m); give the route's steps as a plan");
  }
  return s;
}

}  // namespace

scenario::Scenario defaultScenario(const std::string& model_name) {
  scenario::Scenario s;
  s.name = "flat";
  s.robot = model_name;
  s.source = "<default>";
  return s;
}

scenario::Scenario loadNamedScenario(const std::string& scenarios_dir, const std::string& name,
                                     const std::string& model_name) {
  fs::path path = fs::path(scenarios_dir) / (name + ".yaml");
  if (!fs::is_regular_file(path)) path = fs::path(scenarios_dir) / name;
  if (!fs::is_regular_file(path)) throw std::runtime_error("scenario '" + name + "' not found in " + scenarios_dir);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  try {
    return parse(fs::path(name).filename().string(), text.str(), path.string(), path.parent_path().string(), model_name);
  } catch (const std::runtime_error&) {
    throw;
  } catch (const std::exception& e) {
    throw std::runtime_error(path.string() + ": " + e.what());
  }
}

scenario::Scenario parseInlineScenario(const std::string& yaml_text, const std::string& model_name,
                                       const std::string& scenarios_dir) {
  try {
    return parse("inline", yaml_text, "scenario 'inline'", scenarios_dir, model_name);
  } catch (const std::exception& e) {
    const std::string what = e.what();
    if (what.rfind("scenario 'inline'", 0) == 0) throw std::runtime_error(what);
    throw std::runtime_error("scenario 'inline': " + what);
  }
}

}  // namespace walk::server
