#pragma once
// Where in a walk something happened, in the user's terms (issue 16): which step, which foot,
// the height change and the terrain object it steps onto or off, how far the landing sole is from
// that object's edge, and what a user can change. For fall and stop reasons (ScenarioRun::outcome,
// the server's session).
#include <string>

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

}  // namespace walk::scenario
