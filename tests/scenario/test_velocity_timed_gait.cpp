// The closed loop's joint-velocity re-timing (scenario/velocity_timed_gait.hpp): a walk whose leg
// joints would be faster than their URDF limits is walked slower, or refused naming the joint;
// ScenarioRun and the server's plan job both plan through it.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "walk/gait/velocity_time_scaling.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/scenario/scenario_run.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/scenario/velocity_timed_gait.hpp"

namespace walk::scenario {
namespace {

gait::FootstepPlan smallPlan(double step_time_s, double dsp_time_s) {
  gait::FootstepPlan p = gait::loadFootstepPlan(std::string(WALK_SOURCE_DIR) + "/tests/walk/data/good_small_4.yaml");
  p.defaults.step_time_s = step_time_s;
  p.defaults.dsp_time_s = dsp_time_s;
  return p;
}

double duration(const gait::FootstepPlan& p) {
  double d = p.defaults.initial_dsp_s + p.defaults.final_dsp_s;
  for (std::size_t i = 0; i < p.steps.size(); ++i) d += p.timing(i).step_time_s;
  return d;
}

TEST(VelocityTimedGait, AFastClosedLoopWalkIsSlowedUntilEveryLegJointKeepsItsLimit) {
  const Model model = loadRobot("small");
  const gait::GaitGenerator generator(gait::gaitLimitsFromModel(model), gait::GaitOptions{});
  const control::ControllerOptions copts;
  // 0.35 s steps: the knees at about 1.3x their 7 rad/s in the planned motion.
  const gait::FootstepPlan plan = smallPlan(0.35, 0.07);
  VelocityTimedGaitOptions keep;
  keep.scaling.max_passes = 1;
  keep.refuse = true;
  EXPECT_THROW(
      {
        try {
          velocityTimedGait(model, generator, copts, plan, keep);
        } catch (const gait::PlanError& e) {
          const std::string m = e.what();
          EXPECT_NE(m.find("joint velocity limit: joint '"), std::string::npos) << m;
          EXPECT_NE(m.find("at sample"), std::string::npos) << m;
          throw;
        }
      },
      gait::PlanError);

  const VelocityTimedGait t = velocityTimedGait(model, generator, copts, plan);
  ASSERT_TRUE(t.measured) << t.note;
  EXPECT_GT(t.time_scale, 1.0);
  EXPECT_GE(t.steps_re_timed, 1);
  EXPECT_LE(t.peak.ratio, 1.0) << t.peak.describe(model);
  EXPECT_NEAR(t.gait.duration(), duration(t.plan), 0.006);  // the full-rate gait of the re-timed plan
  EXPECT_NEAR(t.gait.dt_s, generator.options().lqsi.dt_s, 1e-12);
  EXPECT_NE(t.summary(model).find("re-timed for the joint velocity limits"), std::string::npos);

  // Measured at the gait's full rate with the planned motion's IK, the re-timed walk's leg joints
  // keep their limits (the check's 20 ms samples are within 10 % of it).
  const gait::WalkPlan full = gait::WalkPlanner(model, control::plannedMotionOptions(model, t.gait, copts)).plan(t.gait);
  ASSERT_TRUE(full.success) << full.message;
  const gait::JointSpeedPeak p = gait::jointSpeedPeak(model, full, gait::legJointIndices(model));
  EXPECT_LE(p.ratio, 1.1) << p.describe(model);
  std::printf("0.35 s steps: %s; at 5 ms: %s\n", t.summary(model).c_str(), p.describe(model).c_str());
}

TEST(VelocityTimedGait, AWalkTooFastToReTimeIsRefusedNamingTheJoint) {
  const Model model = loadRobot("small");
  const gait::GaitGenerator generator(gait::gaitLimitsFromModel(model), gait::GaitOptions{});
  VelocityTimedGaitOptions o;
  o.scaling.max_time_scale = 1.05;  // the 0.35 s steps need about 1.3x
  // The closed loop's default: walked as requested, the joint named.
  const VelocityTimedGait as_is = velocityTimedGait(model, generator, control::ControllerOptions{}, smallPlan(0.35, 0.07), o);
  EXPECT_EQ(as_is.time_scale, 1.0);
  EXPECT_NE(as_is.note.find("walked as requested, not re-timed: joint '"), std::string::npos) << as_is.note;
  EXPECT_NE(as_is.note.find("beyond the allowed 1.05x"), std::string::npos) << as_is.note;
  o.refuse = true;
  try {
    velocityTimedGait(model, generator, control::ControllerOptions{}, smallPlan(0.35, 0.07), o);
    FAIL() << "expected a refusal";
  } catch (const gait::PlanError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("joint '"), std::string::npos) << m;
    EXPECT_NE(m.find("beyond the allowed 1.05x"), std::string::npos) << m;
  }
}

TEST(VelocityTimedGait, ScenarioRunWalksTheReTimedPlan) {
  Scenario s = loadScenario(std::string(WALK_SOURCE_DIR) + "/scenarios/small_flat_10.yaml");
  s.plan->defaults.step_time_s = 0.35;
  s.plan->defaults.dsp_time_s = 0.07;
  const Model model = loadRobot(s.robot);
  // `joint_velocity_limits: report` (the shipped file's): walked as requested, the joint named.
  ASSERT_EQ(s.joint_velocity_limits, JointVelocityLimits::report);
  const ScenarioWalk as_requested = scenarioWalk(s, scenarioGaitLimits(s, model), &model);
  EXPECT_EQ(as_requested.time_scale, 1.0);
  EXPECT_NE(as_requested.timing_note.find("over a limit: joint '"), std::string::npos) << as_requested.timing_note;
  EXPECT_NEAR(duration(as_requested.plan), duration(*s.plan), 1e-9);
  // The default, `retime`.
  s.joint_velocity_limits = JointVelocityLimits::retime;
  const ScenarioWalk w = scenarioWalk(s, scenarioGaitLimits(s, model), &model);
  EXPECT_GT(w.time_scale, 1.0);
  EXPECT_NE(w.timing_note.find("re-timed"), std::string::npos) << w.timing_note;
  // The plan handed on holds the timing walked.
  EXPECT_NEAR(w.gait.duration(), duration(w.plan), 0.006);
  EXPECT_GT(duration(w.plan), duration(*s.plan));
}

}  // namespace
}  // namespace walk::scenario
