#pragma once
// Footsteps along a route of waypoints until the scenario area's route planner is available: from
// the feet's midpoint, for each waypoint turn in place towards it, walk straight to it and turn in
// place to its heading; each step puts the moving foot step_length beyond the other along the
// path, the last step of a segment brings the feet side by side. Feet keep their lateral
// separation; z is the terrain's support height under each foot. The footsteps are checked
// against the robot afterwards (walk::gait::validatePlan): a route whose steps land on an edge or
// beyond the reach is rejected with the planner's reason.
#include <array>
#include <vector>

#include "walk/gait/footstep_plan.hpp"
#include "walk/server/requests.hpp"

namespace walk::server {

struct RouteStepOptions {
  double step_length_m = 0.05;
  double max_turn_per_step_rad = 0.3;
  double lateral_separation_m = 0.08;  // sole to sole
};

std::vector<gait::FootstepPlanStep> routeFootsteps(const std::vector<Waypoint>& waypoints,
                                                   const std::array<gait::FootPlacement, 2>& start_feet,
                                                   const terrain::Terrain& terrain, const RouteStepOptions& options);

}  // namespace walk::server
