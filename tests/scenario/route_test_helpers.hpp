#pragma once
// What the route planner and footstep search tests share: the small robot's gait limits and a
// standing pair of feet.
#include <array>
#include <cmath>

#include "robots.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"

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

}  // namespace walk::scenario::test
