#pragma once
// A footstep plan asking for optimised COG height -> a plan in cog_height mode `profile` from
// the database (cz_database.hpp), without running the optimisation.
//
// Each step i is looked up at its own (step length, swing height, step time): step length is the
// forward distance of the step's foothold from the other foot, in that foot's heading. The
// canonical walk has two steps; its first step's SSP and DSP knots serve the plan's first step,
// its second step's the last step (and the DSP before settling), their mean every step in
// between. The initial DSP's knots come from step 0, the final DSP's from the last step. Knot
// times are the canonical fractions of the plan's own SSP/DSP intervals; c_z is above the mean
// initial sole height. Throws std::invalid_argument (no steps) or std::out_of_range from the
// lookup naming the step, the parameter and the grid's range.
#include "walk/cog_opt/cz_database.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"

namespace walk::cog_opt {

// Step i's lookup parameters (the initial feet default to the zero-posture soles of `limits`).
std::vector<CzQuery> stepQueries(const gait::FootstepPlan& plan, const gait::GaitLimits& limits);

gait::FootstepPlan optimisedHeightPlan(const gait::FootstepPlan& plan, const gait::GaitLimits& limits, const CzLookup& lookup);

}  // namespace walk::cog_opt
