#include "walk/server/validation.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "walk/scenario/route_planner.hpp"

namespace walk::server {
namespace {

using Reason = std::optional<std::string>;

std::string num(double v) {
  std::ostringstream s;
  s << v;  // prints nan / inf / -inf by name
  return s.str();
}

// A finite number within [lo, hi].
Reason checkNumber(const std::string& field, double v, double lo, double hi) {
  if (!std::isfinite(v)) return field + " is " + num(v);
  if (v < lo || v > hi) return field + " is " + num(v) + ", outside [" + num(lo) + ", " + num(hi) + "]";
  return std::nullopt;
}

Reason checkVector(const std::string& field, const Eigen::Ref<const Eigen::VectorXd>& v, double lo, double hi) {
  for (Eigen::Index i = 0; i < v.size(); ++i)
    if (auto r = checkNumber(field + "[" + std::to_string(i) + "]", v[i], lo, hi)) return r;
  return std::nullopt;
}

Reason checkId(const std::string& field, const std::string& id, std::size_t max_length) {
  if (id.empty()) return field + " is empty";
  if (id.size() > max_length)
    return field + " has " + std::to_string(id.size()) + " characters, more than the limit of " + std::to_string(max_length);
  for (unsigned char c : id)
    if (c < 0x20 || c == 0x7f) return field + " contains the control character " + std::to_string(int(c));
  return std::nullopt;
}

Reason checkExecutionMode(std::uint8_t mode) {
  if (mode != execution_mode::kOverride && mode != execution_mode::kQueue)
    return "execution_mode is " + std::to_string(int(mode)) + ", not 0 (override) or 1 (queue)";
  return std::nullopt;
}

// 0 means "default"; otherwise within (0, hi].
Reason checkOptionalPositive(const std::string& field, double v, double hi) {
  if (!std::isfinite(v)) return field + " is " + num(v);
  if (v < 0.0 || v > hi) return field + " is " + num(v) + ", outside [0, " + num(hi) + "] (0: default)";
  return std::nullopt;
}

}  // namespace

Reason validate(const RequestHeader& header, const ValidationLimits& limits) {
  return checkId("header.client_id", header.client_id, limits.max_id_length);
}

Reason validate(const LoadScenarioRequest& r, const ValidationLimits& limits) {
  if (auto e = validate(r.header, limits)) return e;
  if (r.reset) {
    if (!r.name.empty() || !r.yaml.empty()) return std::string("reset is true but name or yaml is also given");
    return std::nullopt;
  }
  if (r.name.empty() && r.yaml.empty()) return std::string("name and yaml are both empty (give one, or set reset)");
  if (!r.name.empty() && !r.yaml.empty()) return std::string("name '") + r.name + "' and yaml are both given (give one)";
  if (!r.name.empty()) {
    if (auto e = checkId("name", r.name, limits.max_name_length)) return e;
    for (char c : r.name)
      if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '/' || c == '.'))
        return "name '" + r.name + "' contains '" + std::string(1, c) + "' (allowed: letters, digits, _ - . /)";
    if (r.name.find("..") != std::string::npos || r.name.front() == '/')
      return "name '" + r.name + "' leaves the scenarios directory";
  }
  if (r.yaml.size() > limits.max_yaml_bytes)
    return "yaml has " + std::to_string(r.yaml.size()) + " bytes, more than the limit of " + std::to_string(limits.max_yaml_bytes);
  return std::nullopt;
}

Reason validate(const RouteRequest& r, const ValidationLimits& limits) {
  if (auto e = validate(r.header, limits)) return e;
  if (auto e = checkExecutionMode(r.execution_mode)) return e;
  if (r.waypoints.empty()) return std::string("waypoints is empty");
  if (r.waypoints.size() > limits.max_waypoints)
    return "waypoints has " + std::to_string(r.waypoints.size()) + " waypoints, more than the limit of " +
           std::to_string(limits.max_waypoints);
  if (auto e = checkOptionalPositive("step_length", r.step_length_m, limits.max_step_length_m)) return e;
  if (r.step_length_m != 0.0 && r.step_length_m < limits.min_step_length_m)
    return "step_length is " + num(r.step_length_m) + " m, below the smallest step of " + num(limits.min_step_length_m) +
           " m for this robot (0: the default " + num(limits.default_step_length_m) + " m)";
  const double c = std::min(limits.max_abs_coordinate_m, limits.world_bound_m);
  for (std::size_t i = 0; i < r.waypoints.size(); ++i) {
    const std::string f = "waypoints[" + std::to_string(i) + "].";
    const Waypoint& w = r.waypoints[i];
    if (auto e = checkNumber(f + "x", w.x_m, -c, c)) return e;
    if (auto e = checkNumber(f + "y", w.y_m, -c, c)) return e;
    if (auto e = checkNumber(f + "yaw", w.yaw_rad, -4.0 * M_PI, 4.0 * M_PI)) return e;
  }
  return std::nullopt;
}

Reason validate(const FootstepRequest& r, const ValidationLimits& limits) {
  if (auto e = validate(r.header, limits)) return e;
  if (auto e = checkExecutionMode(r.execution_mode)) return e;
  if (r.steps.empty()) return std::string("footstep_data_list is empty");
  if (r.steps.size() > limits.max_footsteps)
    return "footstep_data_list has " + std::to_string(r.steps.size()) + " footsteps, more than the limit of " +
           std::to_string(limits.max_footsteps);
  if (auto e = checkOptionalPositive("default_swing_duration", r.default_swing_time_s, limits.max_duration_s)) return e;
  if (auto e = checkOptionalPositive("default_transfer_duration", r.default_transfer_time_s, limits.max_duration_s)) return e;
  if (auto e = checkOptionalPositive("final_transfer_duration", r.final_transfer_time_s, limits.max_duration_s)) return e;
  const double c = limits.max_abs_coordinate_m;
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const std::string f = "footstep_data_list[" + std::to_string(i) + "].";
    const Footstep& s = r.steps[i];
    if (s.side != robot_side::kLeft && s.side != robot_side::kRight)
      return f + "robot_side is " + std::to_string(int(s.side)) + ", not 0 (left) or 1 (right)";
    if (auto e = checkVector(f + "location", s.p_WSole, -c, c)) return e;
    if (auto e = checkVector(f + "orientation", s.quat_WSole_xyzw, -1.0 - limits.quaternion_norm_tolerance,
                             1.0 + limits.quaternion_norm_tolerance))
      return e;
    const double norm = s.quat_WSole_xyzw.norm();
    if (std::abs(norm - 1.0) > limits.quaternion_norm_tolerance)
      return f + "orientation has norm " + num(norm) + ", not a unit quaternion";
    if (auto e = checkOptionalPositive(f + "swing_height", s.swing_height_m, limits.max_swing_height_m)) return e;
    if (auto e = checkOptionalPositive(f + "swing_duration", s.swing_time_s, limits.max_duration_s)) return e;
    if (auto e = checkOptionalPositive(f + "transfer_duration", s.transfer_time_s, limits.max_duration_s)) return e;
    if (s.has_cog_height) {
      if (auto e = checkNumber(f + "cog_height", s.cog_height_m, 0.0, limits.max_cog_height_m)) return e;
      if (s.cog_height_m <= 0.0) return f + "cog_height is " + num(s.cog_height_m) + ", not positive";
    }
  }
  return std::nullopt;
}

Reason validate(const TerrainEditRequest& r, const ValidationLimits& limits) {
  if (auto e = validate(r.header, limits)) return e;
  if (r.action > terrain_action::kRemove)
    return "action is " + std::to_string(int(r.action)) + ", not 0 (add), 1 (move) or 2 (remove)";
  if (auto e = checkId("object_id", r.object_id, limits.max_id_length)) return e;
  if (r.object_id == "ground") return std::string("object_id 'ground' is the ground plane, which cannot be edited");
  const double c = limits.max_abs_coordinate_m;
  if (r.action == terrain_action::kAdd) {
    if (r.object_type > terrain_type::kOverhead)
      return "object_type is " + std::to_string(int(r.object_type)) + ", not 0 (box), 1 (slope) or 2 (overhead)";
    if (auto e = checkVector("center", r.center_m, -c, c)) return e;
    if (auto e = checkNumber("yaw", r.yaw_rad, -4.0 * M_PI, 4.0 * M_PI)) return e;
    const int n_size = r.object_type == terrain_type::kSlope ? 2 : 3;
    for (int i = 0; i < n_size; ++i) {
      const std::string f = "size[" + std::to_string(i) + "]";
      if (!std::isfinite(r.size_m[i])) return f + " is " + num(r.size_m[i]);
      if (r.size_m[i] <= 0.0) return f + " is " + num(r.size_m[i]) + ", not positive";
      if (r.size_m[i] > limits.max_object_size_m)
        return f + " is " + num(r.size_m[i]) + " m, more than the largest terrain object of " + num(limits.max_object_size_m) +
               " m for this robot";
    }
    if (r.object_type == terrain_type::kSlope) {
      if (auto e = checkNumber("height_start", r.height_start_m, -c, c)) return e;
      if (auto e = checkNumber("height_end", r.height_end_m, -c, c)) return e;
    }
    // The object's footprint (its bounding circle in x, y) and height inside the world bound.
    const double reach = 0.5 * std::hypot(r.size_m[0], r.size_m[1]);
    const double B = limits.world_bound_m;
    for (int i = 0; i < 2; ++i)
      if (std::abs(r.center_m[i]) + reach > B)
        return std::string("the object reaches ") + (i == 0 ? "x" : "y") + " = " + num(r.center_m[i] + (r.center_m[i] < 0 ? -reach : reach)) +
               " m, outside the world bound of +-" + num(B) + " m";
    const double top = r.object_type == terrain_type::kSlope ? std::max(std::abs(r.height_start_m), std::abs(r.height_end_m))
                                                             : std::abs(r.center_m[2]) + 0.5 * r.size_m[2];
    if (top > limits.world_bound_z_m)
      return "the object reaches |z| = " + num(top) + " m, outside the world bound of +-" + num(limits.world_bound_z_m) + " m";
  } else if (r.action == terrain_action::kMove) {
    if (auto e = checkVector("delta", r.delta_m, -c, c)) return e;
    if (auto e = checkNumber("delta_yaw", r.delta_yaw_rad, -4.0 * M_PI, 4.0 * M_PI)) return e;
  }
  return std::nullopt;
}

Reason validate(const CommandRequest& r, const ValidationLimits& limits) {
  if (auto e = validate(r.header, limits)) return e;
  if (r.command > command::kRun)
    return "command is " + std::to_string(int(r.command)) +
           ", not 0 (pause), 1 (resume), 2 (abort), 3 (take control), 4 (release control), 5 (ping) or 6 (run)";
  return std::nullopt;
}

Reason checkObjectInWorld(const terrain::TerrainObject& o, double B, double Bz) {
  const double reach = o.half_size_m.norm();
  for (int i = 0; i < 2; ++i) {
    const double c = o.center_xy_m[i];
    if (std::abs(c) + reach > B)
      return "object '" + o.id + "' would reach " + (i == 0 ? "x" : "y") + " = " + num(c + (c < 0 ? -reach : reach)) +
             " m, outside the world bound of +-" + num(B) + " m";
  }
  const double rise = std::abs(o.top_slope) * o.half_size_m.x();
  const double z = std::max({std::abs(o.top_z_m) + rise, std::abs(o.bottom_z_m)});
  if (z > Bz) return "object '" + o.id + "' would reach |z| = " + num(z) + " m, outside the world bound of +-" + num(Bz) + " m";
  return std::nullopt;
}

ValidationLimits robotValidationLimits(const gait::GaitLimits& robot, ValidationLimits base) {
  const scenario::StepLimits steps = scenario::RoutePlanner(robot).resolveLimits({});
  base.default_step_length_m = steps.step_length_m;
  base.min_step_length_m = 0.1 * steps.step_length_m;
  base.turn_step_rad = steps.turn_step_rad;
  base.max_object_size_m = std::min(25.0 * robot.leg_length_m, 2.0 * base.world_bound_m);
  return base;
}

double estimatedRouteSteps(const RouteRequest& r, double x, double y, const ValidationLimits& limits) {
  const double step = r.step_length_m > 0.0 ? r.step_length_m : limits.default_step_length_m;
  const double turn = limits.turn_step_rad > 0.0 ? limits.turn_step_rad : 0.39;
  double steps = 0.0, yaw_prev = 0.0;
  bool first = true;
  for (const Waypoint& w : r.waypoints) {
    const double d = std::hypot(w.x_m - x, w.y_m - y);
    steps += std::ceil(d / step);
    if (!first) steps += std::floor(std::abs(w.yaw_rad - yaw_prev) / turn);
    first = false;
    x = w.x_m;
    y = w.y_m;
    yaw_prev = w.yaw_rad;
  }
  return steps;
}

Reason checkRouteWork(const RouteRequest& r, double x, double y, const ValidationLimits& limits) {
  const double n = estimatedRouteSteps(r, x, y, limits);
  if (!(n <= static_cast<double>(limits.max_route_steps)))
    return "route needs at least " + num(n) + " footsteps (step_length " +
           num(r.step_length_m > 0 ? r.step_length_m : limits.default_step_length_m) + " m), more than the limit of " +
           std::to_string(limits.max_route_steps);
  return std::nullopt;
}

Reason validate(const Request& request, const ValidationLimits& limits) {
  return std::visit([&](const auto& r) { return validate(r, limits); }, request);
}

}  // namespace walk::server
