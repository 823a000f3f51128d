// Footstep search (internal to the route planner; docs/FOOTSTEP_PLAN.md "Routes: the footstep
// search"): a weighted A* bounded by a count of node expansions over a lattice of foothold poses
// (x, y cells, yaw bins) in the style of the IHMC / ARA* footstep planners. A node is one placed
// foot (side and pose) with its parent, the other foot's last place; its children are the steps
// of the other foot from a fixed set of offsets in the stance foot's frame built from the route's
// step limits (straight steps along the heading, side steps and turns on the spot, long steps
// where the straight one does not land), kept at their exact offsets (the lattice cell is the
// node's key only) and checked by Stepper (terrain, robot, head room, body, swing path). The
// heuristic is a body-path distance and the turn to the goal stance; the search runs with a
// decreasing weight (first pass greedy, later passes closer to A* for a share of the first pass's
// expansions), keeps the cheapest plan, and stops on the expansion budget: no clock decides the
// plan (a wall-clock guard is a safety net only, reported as such). When no plan is found, the
// outcome names the terrain object that blocked the most steps near the goal and why.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "step_check.hpp"

namespace walk::scenario::detail {

struct SearchGoal {
  double x_m = 0, y_m = 0, yaw_rad = 0;
};

struct PlacedStep {
  Side side = Side::Left;
  gait::FootPlacement placement;
};

struct SearchOutcome {
  bool found = false;
  bool budget_spent = false;  // stopped by the expansion budget before a plan was found
  bool wall_guard = false;    // stopped by the wall-clock safety guard
  bool goal_blocked = false;  // the goal's own footholds do not fit (blocking says why)
  // Cut off by the coarse reachability check (reachability.hpp) before any expansion:
  // blocking_object is the object in the way, cut_off_top_m its lowest top, highest_support_m the
  // highest support the feet can reach, reach_cell_m the check's grid cell.
  bool cut_off = false;
  double cut_off_top_m = 0.0, highest_support_m = 0.0, reach_cell_m = 0.0;
  Side goal_side = Side::Left;
  double time_s = 0.0;
  int expansions = 0;
  int passes = 0;
  double closest_m = 0.0;     // nearest approach of the feet's middle to the goal
  Check blocking;             // the most frequent rejection near the goal
  int blocking_object = -1;
};

// Steps from `feet` to the goal stance (both feet at their nominal places about the goal) appended
// to `out` when found. next_swing: index(Side) of the foot that must move first, -1: either.
SearchOutcome searchFootsteps(const Stepper& stepper, const gait::GaitLimits& L, const RoutePlannerOptions& o,
                              const StepLimits& lim, const terrain::Terrain& t,
                              const std::array<gait::FootPlacement, 2>& feet, int next_swing, const SearchGoal& goal,
                              std::vector<PlacedStep>& out);

}  // namespace walk::scenario::detail
