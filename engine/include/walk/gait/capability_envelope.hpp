// A robot's capability envelope (issue 16): the terrain it is known to walk. Largest step up and
// down, steepest ramp, shortest tread and lowest overhead clearance, and the bound on a walk's mean
// ZMP error that a walk inside it keeps. The robot profile states the measured values
// (`envelope:`, docs/ROBOTS.md; measured by `walk-sim campaign`, docs/SCENARIOS.md); what it leaves
// out is derived from the model (the kinematic limits the route planner already enforces, so a
// robot without a profile loses nothing). Requests outside it are refused up front naming the limit
// (scenario::envelopeViolation, used by the route planner and scenarioWalk).
#pragma once

#include <string>

namespace walk::gait {

struct CapabilityEnvelope {
  double max_step_up_m = 0.0;             // height gained by one step (landing above the stance foot)
  double max_step_down_m = 0.0;           // height lost by one step
  double max_ramp_rad = 0.0;              // steepest support under a foothold (tilt from level)
  double min_tread_m = 0.0;               // shortest level support along the walking direction
  double min_overhead_clearance_m = 0.0;  // lowest underside above the support the robot walks under
  double max_mean_zmp_error_m = 0.0;      // bound on a walk's mean |measured - reference ZMP| (xy)
  // Where each value came from: "profile" (the robot profile's path) or "derived from the model".
  std::string source;
};

}  // namespace walk::gait
