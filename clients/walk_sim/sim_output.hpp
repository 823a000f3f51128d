// Output of walk-sim: the pass/fail table, the JSON report and the PNG plots of a run.
#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "walk/scenario/scenario_run.hpp"

namespace walk::sim_tool {

// COG (planned, commanded, estimated, Bullet) and ZMP (reference, model, measured) vs time,
// x, y and z panels, for one run.
void writeRunPlots(const std::string& path, const scenario::ScenarioRun& run);

// One row per report (name, robot, verdict, goal distance, mean/max ZMP error, real-time factor).
void printTable(const std::vector<nlohmann::json>& reports);

void writeJson(const std::string& path, const nlohmann::json& j);

}  // namespace walk::sim_tool
