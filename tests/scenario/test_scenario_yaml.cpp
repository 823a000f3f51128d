// Scenario files: every shipped scenario loads, and bad files are rejected naming the file,
// the field and the value.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "walk/scenario/scenario.hpp"
#include "scenario_test_files.hpp"

using walk::test::shippedAndOpenScenarioFiles;

namespace walk::scenario {
namespace {

const std::string kPlans = std::string(WALK_SOURCE_DIR) + "/scenarios";

std::string errorOf(const std::string& yaml) {
  try {
    parseScenario(yaml, "bad.yaml", kPlans);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "(accepted)";
}

const char* kRouteBody = R"(
robot: small
route:
  waypoints:
    - {x: 0.3, y: 0.0, yaw: 0.0}
timing: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.02}
cog_height: {mode: constant, height_m: 0.19}
)";

TEST(ScenarioYaml, EveryShippedScenarioLoads) {
  const auto files = shippedAndOpenScenarioFiles();
  ASSERT_GE(files.size(), 12u);
  int small = 0, adult = 0;
  for (const std::string& f : files) {
    SCOPED_TRACE(f);
    const Scenario s = loadScenario(f);
    EXPECT_FALSE(s.name.empty());
    EXPECT_TRUE(s.plan.has_value() != s.route.has_value());
    small += s.robot == "small";
    adult += s.robot == "adult";
  }
  EXPECT_GE(small, 6);
  EXPECT_GE(adult, 6);
}

TEST(ScenarioYaml, RouteScenarioParses) {
  const Scenario s = parseScenario(std::string(kRouteBody) + R"(
start: {x: 0.1, y: 0.2, yaw: 0.5}
controller: {pattern: preview, stabiliser: false}
mass_error: {fraction: 0.1, seed: 42}
expect: {goal_tolerance_m: 0.03, max_mean_zmp_error_m: 0.02}
)");
  ASSERT_TRUE(s.route);
  EXPECT_EQ(s.route->waypoints.size(), 1u);
  EXPECT_DOUBLE_EQ(s.start.yaw_rad, 0.5);
  EXPECT_EQ(s.controller.pattern, PatternGenerator::preview);
  EXPECT_FALSE(s.controller.stabiliser);
  EXPECT_DOUBLE_EQ(s.mass_error.fraction, 0.1);
  EXPECT_EQ(s.mass_error.seed, 42u);
  EXPECT_DOUBLE_EQ(s.expect.goal_tolerance_m, 0.03);
  ASSERT_TRUE(s.expect.max_mean_zmp_error_m);
  EXPECT_DOUBLE_EQ(*s.expect.max_mean_zmp_error_m, 0.02);
}

TEST(ScenarioYaml, PlanFileTimingAndCogOverrides) {
  const Scenario s = parseScenario(R"(
robot: small
plan_file: plans/small_flat_10.yaml
timing: {step_time_s: 0.6}
cog_height: {mode: constant, height_m: 0.18}
)", "x.yaml", kPlans);
  ASSERT_TRUE(s.plan);
  EXPECT_DOUBLE_EQ(s.plan->defaults.step_time_s, 0.6);
  EXPECT_DOUBLE_EQ(s.plan->defaults.dsp_time_s, 0.1);  // kept from the plan
  EXPECT_DOUBLE_EQ(s.plan->cog_height.height_m, 0.18);
  EXPECT_EQ(s.plan->steps.size(), 10u);
  EXPECT_NEAR(s.start.x_m, 0.0, 1e-12);  // middle of the plan's initial feet
}

TEST(ScenarioYaml, ErrorsNameFileFieldAndValue) {
  EXPECT_NE(errorOf("route: {}").find("bad.yaml: missing field 'robot'"), std::string::npos);
  EXPECT_NE(errorOf(std::string(kRouteBody) + "rbot: small\n").find("bad.yaml: unknown field 'rbot'"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kRouteBody) + "plan_file: plans/small_flat_10.yaml\n")
                .find("give exactly one of 'plan', 'plan_file' and 'route' (found 2)"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kRouteBody) + "expect: {goal_tolerance_m: -0.1}\n")
                .find("bad.yaml: expect: field 'goal_tolerance_m' = -0.1 must be > 0"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kRouteBody) + "controller: {pattern: mpc}\n")
                .find("controller: field 'pattern' = 'mpc' is not lqsi or preview"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kRouteBody) + "mass_error: {fraction: 1.5}\n")
                .find("mass_error: field 'fraction' = 1.5 must be in [0, 1)"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kRouteBody) + "sim: {physics_dt_s: 0.002, control_period_s: 0.005}\n")
                .find("control_period_s 0.005 s is not a whole number of physics_dt_s 0.002 s"),
            std::string::npos);
  EXPECT_NE(errorOf(std::string(kRouteBody) + "controller: {zmp_feedback: maybe}\n")
                .find("field 'zmp_feedback' = 'maybe' is not true or false"),
            std::string::npos);
}

TEST(ScenarioYaml, RouteErrorsNameTheWaypoint) {
  const std::string e = errorOf(R"(
robot: small
route:
  waypoints:
    - {x: 0.3, y: 0.0, yaw: 0.0}
    - {x: 0.5, y: 0.0, yaw: .nan}
timing: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.02}
cog_height: {mode: constant, height_m: 0.19}
)");
  EXPECT_NE(e.find("bad.yaml: route: waypoint 1: field 'yaw' is NaN"), std::string::npos) << e;
  // Neither 'timing' nor 'cog_height' is needed: the robot's request defaults fill them (ScenarioRun).
  EXPECT_EQ(errorOf("robot: small\nroute: {waypoints: [{x: 1, y: 0, yaw: 0}]}\n"), "(accepted)");
  EXPECT_NE(errorOf("robot: small\nroute: {waypoints: []}\n").find("'waypoints' must be a non-empty list"),
            std::string::npos);
}

TEST(ScenarioYaml, TimingErrorsNameTheValues) {
  const std::string yaml = R"(
robot: small
route: {waypoints: [{x: 0.3, y: 0.0, yaw: 0.0}]}
timing: {step_time_s: 0.5, dsp_time_s: 0.6, swing_height_m: 0.02}
cog_height: {mode: constant, height_m: 0.19}
)";
  EXPECT_NE(errorOf(yaml).find("timing: dsp_time_s 0.6 s must be shorter than step_time_s 0.5 s"), std::string::npos)
      << errorOf(yaml);
}

TEST(ScenarioYaml, PlanErrorsArePrefixedWithTheScenarioFile) {
  const std::string missing = errorOf("robot: small\nplan_file: plans/no_such_plan.yaml\n");
  EXPECT_NE(missing.find("bad.yaml: plan_file 'plans/no_such_plan.yaml'"), std::string::npos) << missing;
  EXPECT_NE(missing.find("cannot open"), std::string::npos) << missing;
  const std::string robot = errorOf("robot: adult\nplan_file: plans/small_flat_10.yaml\n");
  EXPECT_NE(robot.find("the footstep plan is for robot 'small' but the scenario's robot is 'adult'"),
            std::string::npos)
      << robot;
  const std::string inline_step = errorOf(R"(
robot: small
plan:
  defaults: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.02}
  cog_height: {mode: constant, height_m: 0.19}
  steps:
    - {side: right, x: 0.05, y: -0.04, z: 0.0, yaw: .nan}
)");
  EXPECT_NE(inline_step.find("bad.yaml: plan: step 0: field 'yaw' is NaN"), std::string::npos) << inline_step;
  const std::string terrain = errorOf(std::string(kRouteBody) + "terrain: [{id: b, type: box, center: [0, 0]}]\n");
  EXPECT_NE(terrain.find("bad.yaml: terrain: "), std::string::npos) << terrain;
  EXPECT_NE(terrain.find("'center' must be a list of 3 numbers"), std::string::npos) << terrain;
  const std::string syntax = errorOf("robot: [small\n");
  EXPECT_NE(syntax.find("bad.yaml: YAML syntax error"), std::string::npos) << syntax;
}

TEST(ScenarioYaml, LoadScenarioNamesAMissingFile) {
  try {
    loadScenario("/nonexistent/x.yaml");
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.yaml: cannot open the scenario file"), std::string::npos);
  }
}

TEST(ScenarioYaml, HeightSweepProfileHasTheRequestedAcceleration) {
  HeightSweep h;
  h.mean_height_m = 0.17;
  h.amplitude_m = 0.02;
  h.max_accel_mps2 = 4.0;
  const gait::CogHeightSpec spec = heightSweepProfile(h, 1.0, 6.0, 0.0);
  ASSERT_EQ(spec.mode, gait::CogHeightMode::profile);
  ASSERT_GE(spec.profile.size(), 4u);
  const double d_half = std::sqrt(2 * 0.02 * 9.372 / 4.0), d_quarter = std::sqrt(0.02 * 9.372 / 4.0);
  EXPECT_DOUBLE_EQ(spec.profile.front().first, 1.0);
  EXPECT_DOUBLE_EQ(spec.profile.front().second, 0.17);
  EXPECT_NEAR(spec.profile[1].first - spec.profile[0].first, d_quarter, 1e-12);
  EXPECT_DOUBLE_EQ(spec.profile[1].second, 0.19);
  for (std::size_t k = 2; k + 1 < spec.profile.size(); ++k) {
    EXPECT_NEAR(spec.profile[k].first - spec.profile[k - 1].first, d_half, 1e-12);
    EXPECT_NEAR(std::abs(spec.profile[k].second - 0.17), 0.02, 1e-12);
  }
  EXPECT_DOUBLE_EQ(spec.profile.back().second, 0.17);
  EXPECT_LE(spec.profile.back().first, 6.0 + 1e-12);
  // The 9th-degree blend's max |s''| that sets the durations.
  double m = 0.0;
  for (int i = 0; i <= 100000; ++i) {
    const double t = i / 100000.0;
    const double s2 = 2520 * std::pow(t, 3) - 12600 * std::pow(t, 4) + 22680 * std::pow(t, 5) -
                      17640 * std::pow(t, 6) + 5040 * std::pow(t, 7);
    m = std::max(m, std::abs(s2));
  }
  EXPECT_NEAR(m, 9.372, 1e-3);
}

}  // namespace
}  // namespace walk::scenario
