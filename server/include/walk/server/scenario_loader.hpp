#pragma once
// The server's scenario files until the scenario area (walk/scenario) provides its loader: a YAML
// document with
//   robot: small            # optional; must be the robot the server holds
//   start: {x: 0.0, y: 0.0} # optional; midpoint between the feet, standing on the terrain
//   terrain: [...]          # optional; walk::terrain YAML objects (terrain_yaml.hpp)
//   terrain_file: path      # optional, relative to the scenario file
// Other keys (a route, a footstep plan, expectations) are ignored by the server. A footstep plan
// file (scenarios/plans/*.yaml) is a valid scenario: its terrain and robot are used.
#include <string>

#include "walk/server/session.hpp"

namespace walk::server {

// Throws std::runtime_error naming the field ("scenario 'x': start.x is not a number").
SessionScenario parseSessionScenario(const std::string& name, const std::string& yaml_text, const std::string& model_name,
                                     const std::string& base_dir);
// scenarios_dir/<name>.yaml, or scenarios_dir/<name> when that is a file. Throws std::runtime_error
// "scenario 'x' not found in <dir>" or a parse error.
SessionScenario loadNamedScenario(const std::string& scenarios_dir, const std::string& name, const std::string& model_name);

}  // namespace walk::server
