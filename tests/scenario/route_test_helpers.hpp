#pragma once
// What the route planner and footstep search tests share: the small robot's gait limits and a
// standing pair of feet.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <numbers>
#include <string>

#include "robots.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/scenario/foothold.hpp"
#include "walk/scenario/route_planner.hpp"

namespace walk::scenario::test {

inline const gait::GaitLimits& smallLimits() {
  static const gait::GaitLimits L = gait::gaitLimitsFromModel(walk::test::smallRobot());
  return L;
}

// Left and right feet standing at (x, y, z) with heading yaw, separation apart.
inline std::array<gait::FootPlacement, 2> feetAt(double x, double y, double yaw, double separation, double z = 0.0) {
  std::array<gait::FootPlacement, 2> f;
  f[0] = {x - std::sin(yaw) * separation / 2, y + std::cos(yaw) * separation / 2, z, yaw};
  f[1] = {x + std::sin(yaw) * separation / 2, y - std::cos(yaw) * separation / 2, z, yaw};
  return f;
}

// Every step of a planned route against the planner's limits: the sole fits its foothold (kept
// edge_margin_m clear of edges, the toe at most GaitLimits::max_toe_overhang_m beyond an edge over a
// drop deeper than toe_overhang_min_drop_m), lies on the ground height, is within reach, turn and step height
// of the stance foot.
inline void expectStepsWithinLimits(const gait::FootstepPlan& plan, const gait::GaitLimits& L, const StepLimits& lim,
                                    double edge_margin_m = 0.0) {
  gait::FootPlacement feet[2] = {*plan.initial_left, *plan.initial_right};
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    SCOPED_TRACE("step " + std::to_string(i));
    const auto& s = plan.steps[i];
    const gait::FootPlacement& stance = feet[index(otherSide(s.side))];
    const FootholdFit fit = fitFoothold(plan.terrain, L, s.side, s.placement.x_m, s.placement.y_m, s.placement.yaw_rad,
                                        1e-3, edge_margin_m, L.max_toe_overhang_m, L.toe_overhang_min_drop_m);
    EXPECT_TRUE(fit.ok) << footSampleName(fit.bad_sample);
    EXPECT_NEAR(s.placement.z_m, plan.terrain.groundHeight(s.placement.x_m, s.placement.y_m), 1e-9);
    const double d = std::hypot(s.placement.x_m - stance.x_m, s.placement.y_m - stance.y_m);
    EXPECT_LE(d, lim.max_distance_m + 1e-9);
    EXPECT_LE(std::abs(std::remainder(s.placement.yaw_rad - stance.yaw_rad, 2 * std::numbers::pi)),
              lim.turn_step_rad + 1e-9);
    EXPECT_LE(std::abs(s.placement.z_m - stance.z_m), L.max_step_up_m + 1e-9);
    feet[index(s.side)] = s.placement;
  }
}

}  // namespace walk::scenario::test
