// Coarse reachability before the footstep search (internal to the route planner;
// docs/FOOTSTEP_PLAN.md "Routes: the footstep search"): whether the goal can be connected to the
// start at all, decided on a grid of the searched region in well under a millisecond, so that a
// goal cut off by walls is refused at once (naming the wall) instead of after the whole
// expansion budget.
//
// It is conservative with respect to Stepper::check (step_check.hpp): it only refuses what no
// sequence of checked steps can do. The argument, for one foot (the left):
//  - Every foothold is at most the step-height limit H above the foot's previous one (the swing's
//    own rise) and stands on the ground or an object's top; so no foothold is higher than Z, the
//    highest top reached by a chain of supports each starting within H of what is reached (the
//    start feet, the ground plane).
//  - The swing path's samples (k / 8 of the way, k = 1..7) are at most H above the higher
//    foothold, so nowhere higher than Z + H: a point whose support is higher than that is never
//    a sample nor a foothold. A "tall" object is one whose lowest top is above Z + H; a grid cell
//    wholly inside one is blocked.
//  - A swing is at most 2 x the route's 3D step distance long (each foot lands within it of the
//    stance foot; the first swing from the start feet: that plus their distance), so the foot's
//    samples and footholds, in order, are at most s = that / 8 apart. The segments between them
//    never touch a "core" cell (blocked, and every cell within s / 2 of it blocked too), so the
//    foot's path is an 8-connected chain of non-core cells from its start to its goal place.
// When no such chain exists the goal is unreachable; the tall object most in the way (bordering
// the cells the flood reached, weighted toward the goal) is named. Applies only when the swing
// path is checked (RoutePlannerOptions::check_body_room); else it answers "not checked".
#pragma once

#include <array>

#include "step_check.hpp"

namespace walk::scenario::detail {

struct Reachability {
  bool checked = false;      // false: not applicable (the swing path is not checked)
  bool connected = true;
  int blocking_object = -1;  // the tall object most in the way when not connected
  double blocking_top_m = 0.0;      // its lowest top
  double highest_support_m = 0.0;   // Z: the highest support a foothold can be on
  double cell_m = 0.0;              // the grid's cell (0 when no object is tall: no grid needed)
  int cells = 0;
};

// The left foot from feet[0] to goal_left, within [lo, hi] grown by grow_m (the box no foothold
// of the search leaves) and the start feet.
Reachability coarseReachability(const gait::GaitLimits& L, const RoutePlannerOptions& o, const StepLimits& lim,
                                const terrain::Terrain& t, const std::array<gait::FootPlacement, 2>& feet,
                                const Eigen::Vector2d& goal_left, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi,
                                double grow_m);

}  // namespace walk::scenario::detail
