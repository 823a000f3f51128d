#pragma once
// The plan topic (docs/SERVER.md, "The plan topic"): what the control thread hands over when a
// walk takes over (a shared pointer to the immutable gait and the sides of its steps: no copy of
// the gait, no scan between cycles) and the plan message the writer thread makes of it.
#include <array>
#include <cstdint>
#include <memory>
#include <vector>

#include "walk/gait/gait_generator.hpp"
#include "walk/model/pose.hpp"
#include "walk/server/events.hpp"

namespace walk::server {

struct PlanSnapshot {
  std::uint64_t plan_id = 0, revision = 0;
  std::uint8_t kind = plan_kind::kNone;
  bool replanned = false;
  double t0_s = 0.0;  // server clock of the gait's sample 0 (the take-over)
  std::shared_ptr<const gait::GaitTrajectory> gait;  // null: standing, no plan
  std::vector<std::uint8_t> sides;                  // the foot that moves in step i (0 left, 1 right)
  std::array<Pose, 2> X_WSoleStanding;              // no gait: the soles where the robot stands
};

// The footholds of step i are gait.footholds[i + 1][side] (the desired pose of status/footstep);
// its lift-off is the first SSP sample of step i, its touch-down the first DSP sample after it,
// its transfer end the first sample of a later step (or the gait's end); the phases are the runs
// of samples of one (phase, stance, step). Throws std::invalid_argument when the gait has fewer
// footholds than steps + 1.
PlanInfo planInfo(const PlanSnapshot& snapshot);

}  // namespace walk::server
