// The JSON report of scenario runs (the headless runner, the server's scenario tests): per run
// the scenario, robot, verdict with every expectation, the measured outcome, timing and joint
// tracking (Table 7-4).
#pragma once

#include <nlohmann/json.hpp>

#include "walk/scenario/scenario_run.hpp"

namespace walk::scenario {

// wall_time_s: the wall-clock time the run took (measured by the caller); setup_s: construction.
nlohmann::json runReport(const ScenarioRun& run, double wall_time_s, double setup_s);

}  // namespace walk::scenario
