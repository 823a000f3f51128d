#pragma once
// Stateless checks of a request, before it reaches the control loop: non-finite numbers, values
// out of range, unknown enumeration values, empty or oversized strings and lists. The reason of a
// rejection names the field and the value, e.g.
//   "footstep_data_list[3].location[0] is nan"
//   "execution_mode is 7, not 0 (override) or 1 (queue)"
//   "footstep_data_list has 10000 footsteps, more than the limit of 1000"
// Checks that need the server's state (unknown scenario or object id, the robot's reach, who holds
// control) are made by the session and the control authority.
#include <optional>
#include <string>

#include "walk/gait/gait_limits.hpp"
#include "walk/terrain/terrain.hpp"
#include "walk/server/requests.hpp"

namespace walk::server {

struct ValidationLimits {
  std::size_t max_footsteps = 1000;
  std::size_t max_waypoints = 1000;
  std::size_t max_id_length = 64;            // client and object ids
  std::size_t max_name_length = 128;         // scenario names
  std::size_t max_yaml_bytes = 1 << 20;      // inline scenario
  double max_abs_coordinate_m = 1000.0;      // positions, waypoints, terrain centres
  double max_step_length_m = 2.0;
  double max_swing_height_m = 1.0;
  double max_duration_s = 10.0;              // swing / transfer times
  double max_cog_height_m = 5.0;
  double max_object_size_m = 100.0;
  double quaternion_norm_tolerance = 1e-3;   // |q| within 1 +- this
  // Bounded work (docs/SERVER.md, "Bounded work"): robotValidationLimits() derives these from the
  // robot; the defaults here are for the small robot.
  double min_step_length_m = 0.005;       // a route's step_length below this is refused
  double default_step_length_m = 0.05;    // the route planner's step when step_length is 0
  double turn_step_rad = 0.39;            // the route planner's turn per step
  std::size_t max_route_steps = 1000;     // a route estimated to need more footsteps is refused
  double world_bound_m = 100.0;           // terrain objects and waypoints lie within |x|, |y| <= this
  double world_bound_z_m = 10.0;          // terrain objects lie within |z| <= this
};

// Whether a terrain object (as the session holds it, after an edit) lies inside the world bound:
// its footprint's bounding circle within |x|, |y| <= world_bound_m, its top and bottom within
// |z| <= world_bound_z_m. The reason names the object and the bound.
std::optional<std::string> checkObjectInWorld(const terrain::TerrainObject& object, double world_bound_m,
                                              double world_bound_z_m);

// The limits of `base` with the robot-derived ones filled from the robot's gait limits: smallest
// step 0.1 x the route planner's default step (0.25 x leg length), the largest terrain object
// 25 x leg length (capped by the world bound), the turn step of the route planner.
ValidationLimits robotValidationLimits(const gait::GaitLimits& robot, ValidationLimits base = {});

// A lower bound of the footsteps a route needs from the robot at (start_x_m, start_y_m): the legs
// between the waypoints over the step length (the request's, else the default) plus the turns
// over the turn step.
double estimatedRouteSteps(const RouteRequest& request, double start_x_m, double start_y_m,
                           const ValidationLimits& limits = {});
// The route's work bound: nullopt when estimatedRouteSteps() is within max_route_steps, else the
// reason naming the limit.
std::optional<std::string> checkRouteWork(const RouteRequest& request, double start_x_m, double start_y_m,
                                          const ValidationLimits& limits = {});

// std::nullopt when the request is well formed, else the reason.
std::optional<std::string> validate(const Request& request, const ValidationLimits& limits = {});
std::optional<std::string> validate(const RequestHeader& header, const ValidationLimits& limits = {});
std::optional<std::string> validate(const LoadScenarioRequest& request, const ValidationLimits& limits = {});
std::optional<std::string> validate(const RouteRequest& request, const ValidationLimits& limits = {});
std::optional<std::string> validate(const FootstepRequest& request, const ValidationLimits& limits = {});
std::optional<std::string> validate(const TerrainEditRequest& request, const ValidationLimits& limits = {});
std::optional<std::string> validate(const CommandRequest& request, const ValidationLimits& limits = {});

}  // namespace walk::server
