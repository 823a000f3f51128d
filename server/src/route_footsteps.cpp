#include "walk/server/route_footsteps.hpp"

#include <cmath>

namespace walk::server {
namespace {

double wrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }

struct Walker {
  const terrain::Terrain& terrain;
  const RouteStepOptions& o;
  std::vector<gait::FootstepPlanStep>& out;
  Eigen::Vector2d mid;
  double heading;
  Side next = Side::Right;

  gait::FootPlacement place(Side side, const Eigen::Vector2d& center, double yaw) const {
    const double lateral = (side == Side::Left ? 0.5 : -0.5) * o.lateral_separation_m;
    const Eigen::Vector2d p = center + lateral * Eigen::Vector2d(-std::sin(yaw), std::cos(yaw));
    return {p.x(), p.y(), terrain.groundHeight(p.x(), p.y()), yaw};
  }
  void put(Side side, const Eigen::Vector2d& center, double yaw) {
    gait::FootstepPlanStep s;
    s.side = side;
    s.placement = place(side, center, yaw);
    out.push_back(s);
  }
  // Turns in place to `target` heading: the foot on the turning side leads.
  void turnTo(double target) {
    double remaining = wrapAngle(target - heading);
    while (std::abs(remaining) > 1e-6) {
      const double d = std::copysign(std::min(std::abs(remaining), o.max_turn_per_step_rad), remaining);
      const double yaw = heading + d;
      const Side lead = d > 0 ? Side::Left : Side::Right;
      const Side follow = lead == Side::Left ? Side::Right : Side::Left;
      put(lead, mid, yaw);
      put(follow, mid, yaw);
      heading = yaw;
      remaining = wrapAngle(target - heading);
      next = Side::Right;
    }
  }
  void walkTo(const Eigen::Vector2d& goal) {
    const Eigen::Vector2d d = goal - mid;
    const double length = d.norm();
    if (length < 1e-6) return;
    turnTo(std::atan2(d.y(), d.x()));
    const Eigen::Vector2d u = d / length;
    const int n = static_cast<int>(std::ceil(length / o.step_length_m - 1e-9));
    for (int i = 1; i <= n; ++i) {
      const double along = std::min(length, i * o.step_length_m);
      put(next, mid + along * u, heading);
      next = next == Side::Left ? Side::Right : Side::Left;
    }
    put(next, goal, heading);  // side by side at the goal
    next = next == Side::Left ? Side::Right : Side::Left;
    mid = goal;
  }
};

}  // namespace

std::vector<gait::FootstepPlanStep> routeFootsteps(const std::vector<Waypoint>& waypoints,
                                                   const std::array<gait::FootPlacement, 2>& start_feet,
                                                   const terrain::Terrain& terrain, const RouteStepOptions& options) {
  std::vector<gait::FootstepPlanStep> steps;
  const auto& l = start_feet[index(Side::Left)];
  const auto& r = start_feet[index(Side::Right)];
  Walker w{terrain, options, steps, Eigen::Vector2d(0.5 * (l.x_m + r.x_m), 0.5 * (l.y_m + r.y_m)),
           std::atan2(std::sin(l.yaw_rad) + std::sin(r.yaw_rad), std::cos(l.yaw_rad) + std::cos(r.yaw_rad))};
  for (const Waypoint& wp : waypoints) {
    w.walkTo({wp.x_m, wp.y_m});
    w.turnTo(wp.yaw_rad);
  }
  return steps;
}

}  // namespace walk::server
