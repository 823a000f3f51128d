// The capability envelope check of a footstep plan (issue 16): every step's height change, every
// foothold's support tilt and tread length, and the overhead clearance above every foothold, against
// the robot's envelope (gait::CapabilityEnvelope, in gait::GaitLimits). The route planner runs it on
// every route it plans (RouteError) and scenarioWalk on every footstep plan (ScenarioError), so
// walk-sim and the server refuse a request outside the envelope before walking, naming the limit.
#pragma once

#include <array>
#include <optional>
#include <span>
#include <string>

#include "walk/gait/capability_envelope.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/terrain/terrain.hpp"

namespace walk::scenario {

struct EnvelopeViolation {
  int step = -1;           // index into the steps
  std::string limit;       // "max_step_up_m", "max_step_down_m", "max_ramp_deg", "min_tread_m", "min_overhead_clearance_m"
  double value = 0.0;      // what the step needs (m, or degrees for the ramp)
  double bound = 0.0;      // the envelope's value (same unit)
  // "step 3 (left foot at x 0.400, y 0.040): a step up of 0.050 m, above the robot's largest step up
  // of 0.040 m (capability envelope, robot profile .../small.profile.yaml)"
  std::string message;
};

// Length of the level support through (x, y) along the heading yaw_rad (at most 2 x reach_m): the
// run of samples (2.5 mm) whose support height is within 1 mm of z_m. +inf when it reaches
// reach_m on both sides.
double treadLength(const terrain::Terrain& terrain, double x_m, double y_m, double z_m, double yaw_rad,
                   double reach_m = 1.0);

// The first step outside the envelope, or nothing. feet: the feet before the first step.
std::optional<EnvelopeViolation> envelopeViolation(const gait::CapabilityEnvelope& envelope,
                                                   const std::array<gait::FootPlacement, 2>& feet,
                                                   std::span<const gait::FootstepPlanStep> steps,
                                                   const terrain::Terrain& terrain);

}  // namespace walk::scenario
