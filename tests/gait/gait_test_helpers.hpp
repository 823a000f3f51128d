// Shared inputs of the gait tests: the small robot's limits and plan text.
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <string>

#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/foot_pose.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/gait/support_schedule.hpp"
#include "walk/gait/zmp_reference_builder.hpp"
#include "walk/model/urdf_loader.hpp"

namespace walk::gait::test {

inline const GaitLimits& smallLimits() {
  static const GaitLimits limits = gaitLimitsFromModel(loadUrdf(robotUrdfPath("small")));
  return limits;
}
inline const GaitLimits& adultLimits() {
  static const GaitLimits limits = gaitLimitsFromModel(loadUrdf(robotUrdfPath("adult")));
  return limits;
}

inline std::string scenarioPath(const std::string& name) {
  return std::string(WALK_SOURCE_DIR) + "/scenarios/plans/" + name;
}

// A plan with its support schedule, footholds and ZMP reference (the inputs of the COG height).
struct BuiltReference {
  FootstepPlan plan;
  SupportSchedule schedule;
  Footholds footholds;
  lqsi::ZmpReference zmp{Eigen::Vector3d::Zero()};
};
inline BuiltReference buildReference(FootstepPlan plan, const GaitLimits& limits) {
  BuiltReference b;
  b.plan = std::move(plan);
  b.schedule = SupportSchedule(b.plan);
  b.footholds = resolveFootholds(b.plan, initialFeet(b.plan, limits));
  b.zmp = buildZmpReference(b.schedule, b.footholds, limits);
  return b;
}

// A valid small-robot plan header; steps appended by the caller.
inline std::string smallPlanHeader(const std::string& cog = "{mode: constant, height_m: 0.19}") {
  return "robot: small\n"
         "defaults: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.02}\n"
         "cog_height: " + cog + "\n"
         "initial:\n  left: {x: 0, y: 0.04, z: 0, yaw: 0}\n  right: {x: 0, y: -0.04, z: 0, yaw: 0}\n";
}

// Straight steps of `length` m: right, left, ... n steps.
inline std::string straightSteps(int n, double length) {
  std::string s = "steps:\n";
  for (int i = 0; i < n; ++i) {
    const bool right = i % 2 == 0;
    s += std::string("  - {side: ") + (right ? "right" : "left") + ", x: " + std::to_string(length * (i + 1)) +
         ", y: " + (right ? "-0.04" : "0.04") + ", z: 0, yaw: 0}\n";
  }
  return s;
}

// Expects f() to throw PlanError whose message contains `needle` and whose step is `step`.
inline void expectPlanError(const std::function<void()>& f, int step, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no PlanError, expected one containing '" << needle << "'";
  } catch (const PlanError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << "message: " << e.what();
    EXPECT_EQ(e.step, step) << "message: " << e.what();
  }
}

}  // namespace walk::gait::test
