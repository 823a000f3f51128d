#pragma once
// Where in a walk something happened, in the user's terms (issue 16): which step, which foot,
// the height change and the terrain object it steps onto or off, how far the landing sole is from
// that object's edge, and what a user can change. For fall and stop reasons (ScenarioRun::outcome,
// the server's session).
#include <cstddef>
#include <string>
#include <vector>

#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/terrain/terrain.hpp"

namespace walk::scenario {

// "step 6 of 12 (the right foot, single support): a step down of 4.0 cm from 'ledge' onto
// the ground, its heel 7 mm from an edge behind it" for the gait sample at t_s (clamped to the
// gait; `plan` is the gait's footstep plan, `terrain` the one walked).
std::string walkContext(const gait::GaitTrajectory& gait, const gait::FootstepPlan& plan, const terrain::Terrain& terrain,
                        const gait::GaitLimits& limits, double t_s);

// What a user can change for a failure during the walk context at t_s: for a step up or down the
// step height against the robot's limit, slower steps and the edge margin; for level ground the
// step length and time.
std::string walkAdvice(const gait::GaitTrajectory& gait, const gait::FootstepPlan& plan, const gait::GaitLimits& limits,
                       double t_s);

// The walk context and advice of every step of a gait (in the air, just landed), made once with
// the gait (off the control loop), so that a fall or a stop found in the loop is described by
// copying one of them, without allocating (the server's session).
struct StepContexts {
  std::vector<std::string> in_air, landed, advice;  // per gait step (GaitTrajectory::footholds - 1)
  std::string before_first, before_first_advice;
  // "step 6 of 12 (the right foot, in the air): a step down ...; the step down is 4.0 cm of ..."
  // for the gait sample at t_s, written into out (truncated to size); no allocation.
  void describe(const gait::GaitTrajectory& gait, double t_s, char* out, std::size_t size) const;
};

// plan: the gait's footstep plan, or a plan without steps for a gait that has none of its own
// (a spliced gait): the moving foot is then the one whose foothold changes.
StepContexts stepContexts(const gait::GaitTrajectory& gait, const gait::FootstepPlan& plan,
                          const terrain::Terrain& terrain, const gait::GaitLimits& limits);

}  // namespace walk::scenario
