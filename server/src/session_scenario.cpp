#include "walk/server/session_scenario.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "walk/gait/footstep_plan.hpp"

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
  if (s.robot != model_name)
    throw std::runtime_error(where + ": robot is '" + s.robot + "' but this server holds the '" + model_name + "' robot");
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
