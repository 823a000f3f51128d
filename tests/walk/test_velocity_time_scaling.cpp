// Joint velocity limits by re-timing (gait/velocity_time_scaling.hpp): the shipped small robot's
// 4-step plan moves a knee faster than its URDF limit at the requested timing; re-timed, every
// joint keeps its limit, and the re-timed plan is the request with every duration scaled.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "walk/gait/velocity_time_scaling.hpp"
#include "walk_test_helpers.hpp"

namespace walk::gait {
namespace {

using test::robot;

std::string dataPath(const std::string& file) { return std::string(WALK_SOURCE_DIR) + "/tests/walk/data/" + file; }

MakeWalk pipeline(const GaitGenerator& generator, const WalkPlanner& planner) {
  return [&](const FootstepPlan& p) {
    GaitTrajectory g = generator.generate(p);
    WalkPlan w = planner.plan(g);
    return std::make_pair(std::move(g), std::move(w));
  };
}

TEST(VelocityTimeScaling, TimeScaledPlanScalesEveryDurationAndKeepsTheFootholds) {
  const FootstepPlan plan = loadFootstepPlan(dataPath("good_small_4.yaml"));
  const FootstepPlan slow = timeScaledPlan(plan, 1.25);
  EXPECT_DOUBLE_EQ(slow.defaults.step_time_s, 1.25 * plan.defaults.step_time_s);
  EXPECT_DOUBLE_EQ(slow.defaults.dsp_time_s, 1.25 * plan.defaults.dsp_time_s);
  EXPECT_DOUBLE_EQ(slow.defaults.initial_dsp_s, 1.25 * plan.defaults.initial_dsp_s);
  EXPECT_DOUBLE_EQ(slow.defaults.final_dsp_s, 1.25 * plan.defaults.final_dsp_s);
  EXPECT_DOUBLE_EQ(slow.defaults.swing_height_m, plan.defaults.swing_height_m);
  ASSERT_EQ(slow.steps.size(), plan.steps.size());
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    EXPECT_DOUBLE_EQ(slow.steps[i].placement.x_m, plan.steps[i].placement.x_m);
    EXPECT_DOUBLE_EQ(slow.timing(i).step_time_s, 1.25 * plan.timing(i).step_time_s);
  }
  EXPECT_THROW(timeScaledPlan(plan, 0.0), std::invalid_argument);
  EXPECT_THROW(timeScaledPlan(plan, std::nan("")), std::invalid_argument);
  std::vector<double> phases(plan.steps.size() + 2, 1.0);
  phases[2] = 1.5;  // step 1 only
  const FootstepPlan one = phaseScaledPlan(plan, phases);
  EXPECT_DOUBLE_EQ(one.timing(1).step_time_s, 1.5 * plan.timing(1).step_time_s);
  EXPECT_DOUBLE_EQ(one.timing(1).dsp_time_s, 1.5 * plan.timing(1).dsp_time_s);
  EXPECT_DOUBLE_EQ(one.timing(0).step_time_s, plan.timing(0).step_time_s);
  EXPECT_DOUBLE_EQ(one.defaults.initial_dsp_s, plan.defaults.initial_dsp_s);
  EXPECT_THROW(phaseScaledPlan(plan, std::vector<double>(plan.steps.size(), 1.0)), std::invalid_argument);
}

TEST(VelocityTimeScaling, AKneeTooFastAtTheRequestedTimingIsReTimedUnderItsLimit) {
  const Model& model = robot("small");
  const FootstepPlan plan = loadFootstepPlan(dataPath("good_small_4.yaml"));
  const GaitGenerator generator(gaitLimitsFromModel(model), GaitOptions{});
  const WalkPlanner planner(model, WalkPlannerOptions{});
  const MakeWalk make_walk = pipeline(generator, planner);

  // At the requested timing: one plan, refused, naming the joint and the sample.
  VelocityTimeScalingOptions keep;
  keep.max_passes = 1;
  const VelocityTimedWalk as_requested = planWithinJointVelocityLimits(model, plan, make_walk, keep);
  ASSERT_TRUE(as_requested.walk.success) << as_requested.walk.message;
  EXPECT_GT(as_requested.peak.ratio, 1.0) << as_requested.peak.describe(model);
  EXPECT_FALSE(as_requested.within_limits);
  EXPECT_NE(as_requested.message.find("joint '"), std::string::npos) << as_requested.message;
  EXPECT_NE(as_requested.message.find("at sample"), std::string::npos) << as_requested.message;

  // Re-timed: every joint with a rated limit under it, slower by about the peak's ratio.
  const VelocityTimedWalk timed = planWithinJointVelocityLimits(model, plan, make_walk);
  ASSERT_TRUE(timed.walk.success) << timed.walk.message;
  EXPECT_TRUE(timed.within_limits) << timed.message;
  EXPECT_LE(timed.peak.ratio, 1.0) << timed.peak.describe(model);
  EXPECT_GT(timed.time_scale, 1.0);
  EXPECT_LT(timed.time_scale, as_requested.peak.ratio / 0.97 + 1e-9);  // no phase slowed more than needed
  ASSERT_EQ(timed.phase_scale.size(), plan.steps.size() + 2);
  // Only the phases with a joint too fast are slowed; the others keep the requested timing.
  EXPECT_GE(timed.steps_re_timed, 1);
  EXPECT_LT(timed.steps_re_timed, static_cast<int>(plan.steps.size()) + 2);
  for (std::size_t i = 0; i < plan.steps.size(); ++i)
    EXPECT_NEAR(timed.plan.timing(i).step_time_s, timed.phase_scale[i + 1] * plan.timing(i).step_time_s, 1e-12);
  EXPECT_EQ(timed.plan.defaults.initial_dsp_s, timed.phase_scale.front() * plan.defaults.initial_dsp_s);
  std::printf("requested timing: %s; re-timed in %d plans (%d phases slowed, the walk x%.3f as long): %s\n",
              as_requested.peak.describe(model).c_str(), timed.passes, timed.steps_re_timed, timed.time_scale,
              timed.peak.describe(model).c_str());
}

}  // namespace
}  // namespace walk::gait
