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
#include <memory>
#include <string>

#include "walk/cog_opt/cz_database.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"

namespace walk::cog_opt {

// Step i's lookup parameters (the initial feet default to the zero-posture soles of `limits`).
std::vector<CzQuery> stepQueries(const gait::FootstepPlan& plan, const gait::GaitLimits& limits);

gait::FootstepPlan optimisedHeightPlan(const gait::FootstepPlan& plan, const gait::GaitLimits& limits, const CzLookup& lookup);

// The shipped database: walk::dataDir() + "/scenarios/cz_database/cz_database.json".
std::string defaultCzDatabasePath();

// The database at `path`, read from disk on its first use in the process and shared from then
// on (every re-plan of every session, scenario run and planner thread uses the one loaded copy;
// a database rebuilt on disk is seen after a restart). Thread-safe. Throws std::runtime_error
// naming the path when it does not exist or does not parse (nothing is kept then: a later call
// tries again).
std::shared_ptr<const CzDatabase> sharedCzDatabase(const std::string& path);

// Resolves the request of cog_height mode `optimised` (footstep_plan.hpp): takes the database
// (plan.cog_height.database, or defaultCzDatabasePath() when empty) from sharedCzDatabase(),
// takes plan.robot's table
// and returns optimisedHeightPlan() - the plan in mode `profile`. A plan in any other mode is
// returned unchanged. Throws gait::PlanError "cog_height mode 'optimised': ..." naming the
// database path when it is missing or unreadable, the robot when the database has no table for
// it, and the step, parameter, value and grid range when a step is outside the grid (the
// PlanError's step is that step).
gait::FootstepPlan resolveOptimisedHeight(const gait::FootstepPlan& plan, const gait::GaitLimits& limits);

}  // namespace walk::cog_opt
