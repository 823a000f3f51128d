#pragma once
// The shipped robots' gait limits, loaded once per benchmark process (route planner and footstep
// search benchmarks).
#include <string>

#include "walk/gait/gait_limits.hpp"
#include "walk/model/urdf_loader.hpp"

namespace walk::bench {

inline const gait::GaitLimits& limitsOf(const std::string& robot) {
  static const gait::GaitLimits small = gait::gaitLimitsFromModel(loadUrdf(robotUrdfPath("small")));
  static const gait::GaitLimits adult = gait::gaitLimitsFromModel(loadUrdf(robotUrdfPath("adult")));
  return robot == "small" ? small : adult;
}

}  // namespace walk::bench
