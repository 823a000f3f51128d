#pragma once
// A scenario report (walk-sim run: report.json with each run's trajectory, walk-sim run
// --trajectory-hz) as a walk-viewer recording (docs/VIEWER.md, "Replay of a scenario report"):
// the header (robot, joints, files to serve, the report's verdict), the scenario, its terrain,
// the planned footsteps, every trajectory frame as a state message and the verdict as the last
// walking message. The page scrubs it like a recorded walk.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace walk::viewer {

// True when `text` is a suite report ({"runs": [...]}) rather than a recording (JSON lines).
bool isScenarioReport(const std::string& text);

// The recording's lines. run_name: the run's scenario name ("" = the first run with a
// trajectory); model: the robot to draw ("" = the run's robot, resolved beside its scenario file).
// Throws std::runtime_error naming what is missing (no such run, a run without a trajectory:
// "run walk-sim run with --trajectory-hz > 0", a robot that does not load).
std::vector<std::string> reportRecording(const nlohmann::json& report, const std::string& report_path,
                                         const std::string& run_name, const std::string& model);

}  // namespace walk::viewer
