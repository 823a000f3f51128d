#include "walk/server/scenario_loader.hpp"

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "walk/terrain/terrain_yaml.hpp"

namespace walk::server {
namespace fs = std::filesystem;

SessionScenario parseSessionScenario(const std::string& name, const std::string& yaml_text, const std::string& model_name,
                                     const std::string& base_dir) {
  const std::string where = "scenario '" + (name.empty() ? std::string("inline") : name) + "': ";
  SessionScenario out;
  out.name = name.empty() ? "inline" : name;
  out.yaml = yaml_text;
  YAML::Node doc;
  try {
    doc = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(where + "YAML error at line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  }
  if (!doc.IsNull() && !doc.IsMap()) throw std::runtime_error(where + "the document is not a map of fields");
  try {
    if (doc["robot"]) {
      const std::string robot = doc["robot"].as<std::string>();
      if (robot != model_name)
        throw std::runtime_error(where + "robot is '" + robot + "' but this server holds the '" + model_name + "' robot");
    }
    if (doc["start"]) {
      const YAML::Node s = doc["start"];
      if (!s.IsMap() || !s["x"] || !s["y"]) throw std::runtime_error(where + "start needs x and y");
      out.start_xy_m = {s["x"].as<double>(), s["y"].as<double>()};
      if (!out.start_xy_m.allFinite()) throw std::runtime_error(where + "start is not finite");
    }
    if (doc["terrain_file"]) {
      fs::path p = doc["terrain_file"].as<std::string>();
      if (p.is_relative()) p = fs::path(base_dir) / p;
      out.terrain = terrain::loadTerrainFile(p.string());
    }
    if (doc["terrain"]) terrain::addTerrainObjects(doc["terrain"], out.terrain);
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(where + "line " + std::to_string(e.mark.line + 1) + ": " + e.msg);
  } catch (const terrain::TerrainError& e) {
    throw std::runtime_error(where + e.what());
  }
  return out;
}

SessionScenario loadNamedScenario(const std::string& scenarios_dir, const std::string& name, const std::string& model_name) {
  fs::path path = fs::path(scenarios_dir) / (name + ".yaml");
  if (!fs::is_regular_file(path)) path = fs::path(scenarios_dir) / name;
  if (!fs::is_regular_file(path)) throw std::runtime_error("scenario '" + name + "' not found in " + scenarios_dir);
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return parseSessionScenario(name, text.str(), model_name, path.parent_path().string());
}

}  // namespace walk::server
