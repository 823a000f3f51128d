// A scenario run end to end in Bullet with the closed-loop controller: the small robot's flat
// 10-step walk (construction, stepping, logging, outcome and expectations).
#include <gtest/gtest.h>

#include <cmath>

#include "walk/scenario/scenario_run.hpp"
#include "walk/scenario/terrain_generator.hpp"

namespace walk::scenario {
namespace {

const Scenario& smallFlat() {
  static const Scenario s = loadScenario(scenarioDir() + "/small_flat_10.yaml");
  return s;
}

TEST(ScenarioRun, SetsUpTheRobotOnTheGaitsFirstFootholds) {
  ScenarioRun run(smallFlat());
  EXPECT_EQ(run.plan().steps.size(), 10u);
  EXPECT_NEAR(run.goal().x_m, 0.45, 1e-9);  // middle of the last footholds
  EXPECT_NEAR(run.goal().y_m, 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(run.plannerMassRatio(), 1.0);
  // Standing where the gait starts: the feet middle at the plan's initial feet.
  const RunOutcome o = run.outcome();
  EXPECT_NEAR(o.final_feet_middle.x(), 0.0, 2e-3);
  EXPECT_NEAR(o.final_feet_middle.y(), 0.0, 2e-3);
  EXPECT_FALSE(o.fell);
  // The first cycles run and are logged; the outcome reflects the fall detector.
  for (int i = 0; i < 20; ++i) ASSERT_TRUE(run.step());
  ASSERT_EQ(run.log().size(), 20u);
  EXPECT_NEAR(run.time(), 20 * 0.005, 1e-9);
  EXPECT_NEAR(run.log().back().p_WCogBullet.z(), run.log().back().p_WCogPlanned.z(), 0.01);
}

TEST(ScenarioRun, MassErrorScalesThePlannersModelOnly) {
  Scenario s = smallFlat();
  s.mass_error = {0.1, 42};
  ScenarioRun run(s);
  EXPECT_NE(run.plannerMassRatio(), 1.0);
  EXPECT_NEAR(run.plannerMassRatio(), 1.0, 0.1);
  EXPECT_DOUBLE_EQ(run.trueModel().total_mass_kg, run.world().model().total_mass_kg);
}

TEST(ScenarioRun, RejectedRouteNamesTheScenario) {
  Scenario s = parseScenario(R"(
robot: small
terrain: [{id: wall, type: box, center: [0.4, 0.0, 0.1], size: [0.3, 4.0, 0.2]}]
route: {waypoints: [{x: 0.15, y: 0, yaw: 0}, {x: 0.8, y: 0, yaw: 0}]}
timing: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.02}
cog_height: {mode: terrain, height_m: 0.19}
)", "wall.yaml");
  try {
    ScenarioRun run(s);
    FAIL();
  } catch (const ScenarioError& e) {
    EXPECT_NE(std::string(e.what()).find("wall.yaml: route: waypoint 1"), std::string::npos) << e.what();
  }
}

// A route scenario with neither 'timing' nor 'cog_height' walks with the robot's request
// defaults (the profile's, else those derived from the leg), as a route request to the server
// does, and reaches its goal in Bullet.
TEST(ScenarioRun, RouteWithoutTimingWalksWithTheRobotsRequestDefaults) {
  const Scenario s = parseScenario("robot: small\nroute: {waypoints: [{x: 0.3, y: 0.0, yaw: 0.0}]}\n", "bare_route.yaml");
  EXPECT_FALSE(s.timing.has_value());
  EXPECT_FALSE(s.cog_height.has_value());
  ScenarioRun run(s);
  const GeneratorWalk d = requestWalkDefaults(run.trueModel(), scenarioGaitLimits(s, run.trueModel()));
  ASSERT_FALSE(run.plan().steps.empty());
  EXPECT_DOUBLE_EQ(run.plan().timing(0).step_time_s, d.timing.step_time_s);
  EXPECT_DOUBLE_EQ(run.plan().timing(0).swing_height_m, d.timing.swing_height_m);
  EXPECT_EQ(run.plan().cog_height.mode, gait::CogHeightMode::terrain);
  EXPECT_DOUBLE_EQ(run.plan().cog_height.height_m, d.cog_height_m);
  run.runToEnd();
  const Verdict v = run.verdict();
  EXPECT_TRUE(v.passed) << v.summary();
}

// The acceptance check of issue 5 for the small robot on flat ground: it walks the 10 steps
// without falling and ends within 5 cm of the goal.
TEST(ScenarioRun, SmallFlatTenStepsMeetsItsExpectations) {
  ScenarioRun run(smallFlat());
  run.runToEnd();
  const Verdict v = run.verdict();
  EXPECT_TRUE(v.passed) << v.summary();
  const JointTracking t = run.jointTracking();
  EXPECT_GT(t.samples, 0);
  for (double e : t.mean_abs_error_rad) EXPECT_TRUE(std::isfinite(e));
}

}  // namespace
}  // namespace walk::scenario
