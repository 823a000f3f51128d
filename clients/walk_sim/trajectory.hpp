// A run's trajectory for the browser view's replay of a scenario report (docs/VIEWER.md,
// "Replay of a scenario report"): walk-sim run --trajectory-hz HZ adds it to each run's report.
#pragma once

#include <string>

#include <nlohmann/json.hpp>

#include "walk/scenario/scenario_run.hpp"

namespace walk::sim_tool {

// Samples a run after each control cycle at about `hz` (the first cycle and the last one always):
// time, mode, support phase, stance, step, pelvis and sole poses, joint angles and velocities,
// the joint targets sent, COG planned / actual, ZMP reference / model / measured.
class TrajectoryRecorder {
 public:
  TrajectoryRecorder(const scenario::ScenarioRun& run, double hz);  // throws std::invalid_argument for hz <= 0
  void sample(const scenario::ScenarioRun& run, bool last = false);
  // {"hz", "joints", "frames": [...], "footsteps": [{side, sole {p, q}, lift_off, touch_down,
  // transfer_end}], "terrain": {"ground_z", "objects": [{id, kind, center, yaw, half, bottom, top,
  // slope}]}}: poses as {p: [x, y, z], q: [x, y, z, w]}.
  nlohmann::json toJson(const scenario::ScenarioRun& run) const;
  int frames() const { return static_cast<int>(frames_.size()); }

 private:
  double period_s_;
  double next_s_ = 0.0;
  nlohmann::json frames_ = nlohmann::json::array();
};

}  // namespace walk::sim_tool
