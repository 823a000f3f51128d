#pragma once
// The scenarios a session loads: walk::scenario's format (docs/SCENARIOS.md, scenarios/*.yaml,
// walk::scenario::parseScenario). A footstep plan file (scenarios/plans/*.yaml, a document with
// `steps:`) is accepted too: it becomes a scenario with that plan, its terrain and its robot.
#include <string>

#include "walk/scenario/scenario.hpp"

namespace walk::server {

// The flat-ground scenario a server starts with when none is named: the robot standing at the
// origin, no walk.
scenario::Scenario defaultScenario(const std::string& model_name);

// scenarios_dir/<name>.yaml, or scenarios_dir/<name> when that is a file. Throws
// std::runtime_error: "scenario 'x' not found in <dir>", a parse error naming the file and the
// field, or "robot is 'adult' but this server holds the 'small' robot".
scenario::Scenario loadNamedScenario(const std::string& scenarios_dir, const std::string& name,
                                     const std::string& model_name);
// Inline YAML; errors start with "scenario 'inline': ". Relative files resolve in scenarios_dir.
scenario::Scenario parseInlineScenario(const std::string& yaml_text, const std::string& model_name,
                                       const std::string& scenarios_dir);

}  // namespace walk::server
