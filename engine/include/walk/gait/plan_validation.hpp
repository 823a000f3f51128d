// Checking a footstep plan against the robot and the terrain before anything is solved.
// Every rejection is a PlanError naming the step index and the reason, e.g.
//   "step 5: 0.42 m from the stance foot, beyond the leg's reach of 0.19 m"
//   "step 2: overlaps the other foot"
//   "step 3: 0.20 m above the stance foot, beyond the robot's step-up limit of 0.06 m"
#pragma once

#include <utility>

#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"

namespace walk::gait {

// The initial feet: the plan's, or beside each other at the zero-posture sole positions on the
// ground under them. Index by index(Side).
std::array<FootPlacement, 2> initialFeet(const FootstepPlan& plan, const GaitLimits& limits);

// Throws PlanError for the first problem found (plan order: robot, COG height, initial feet,
// then step by step): robot name mismatch, swing height beyond the robot, a foot whose z is not
// on the terrain or that hangs over an edge, reach, step-up, relative yaw, overlapping feet,
// crossing legs, COG height out of the robot's range.
void validatePlan(const FootstepPlan& plan, const GaitLimits& limits);

// Whether two feet (sole poses, horizontal footprints from limits) overlap in the xy plane.
bool feetOverlap(const GaitLimits& limits, Side side_a, const FootPlacement& a, Side side_b,
                 const FootPlacement& b);

}  // namespace walk::gait
