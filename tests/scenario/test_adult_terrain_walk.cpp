// The adult robot walks terrain from a ROUTE with DEFAULT options (no `controller:` keys) in the
// Bullet closed loop (issue 16): 15 cm stairs up and down, 10-degree ramps up and down
// (tests/scenario/data/adult/). What the scenario keys chose before comes from the robot profile's
// terrain gait and the footholds (meshes/adult/adult.profile.yaml, docs/SCENARIOS.md).
#include <gtest/gtest.h>

#include <cstdio>

#include "walk/gait/terrain_gait_options.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/scenario/scenario_run.hpp"

using namespace walk;
using namespace walk::scenario;

namespace {

Scenario adultScenario(const char* name) {
  return loadScenario(std::string(WALK_SOURCE_DIR) + "/tests/scenario/data/adult/" + name + ".yaml");
}

class AdultTerrainWalk : public ::testing::TestWithParam<const char*> {};

TEST_P(AdultTerrainWalk, FromARouteWithDefaultOptions) {
  const Scenario s = adultScenario(GetParam());
  ASSERT_TRUE(s.route.has_value()) << "a route, not a hand-made footstep plan";
  ASSERT_FALSE(s.controller.angular_momentum_task.has_value()) << "default options: no controller keys";
  ASSERT_FALSE(s.controller.stairs_posture.has_value());
  ASSERT_FALSE(s.controller.gait.has_value());
  RunOptions o;
  o.log = false;
  ScenarioRun run(s, o);
  run.runToEnd();
  const RunOutcome out = run.outcome();
  std::printf("%s: %d steps, final feet middle (%.4f, %.4f) m, goal (%.4f, %.4f) m, mean ZMP error %.4f m\n",
              GetParam(), static_cast<int>(run.plan().steps.size()), out.final_feet_middle.x(),
              out.final_feet_middle.y(), out.goal.x_m, out.goal.y_m, out.zmp_error.mean_m());
  EXPECT_TRUE(run.verdict().passed) << run.verdict().summary();
}

INSTANTIATE_TEST_SUITE_P(Routes, AdultTerrainWalk,
                         ::testing::Values("adult_stairs_route_15cm", "adult_ramps_route_10deg"));

// The route over the 15 cm stairs: the feet meet on every tread (no swing rises two risers), and
// the walk has high risers, so the profile's terrain gait switches the L_z row off for it.
TEST(AdultTerrainWalk, StairsRoutePlacesBothFeetOnEveryTread) {
  const Scenario s = adultScenario("adult_stairs_route_15cm");
  const Model model = loadRobot(s.robot);
  const gait::GaitLimits limits = scenarioGaitLimits(s, model);
  const ScenarioWalk w = scenarioWalk(s, limits);
  ASSERT_TRUE(w.plan.initial_left && w.plan.initial_right);
  std::array<double, 2> z{w.plan.initial_left->z_m, w.plan.initial_right->z_m};
  for (std::size_t k = 0; k < w.plan.steps.size(); ++k) {
    const auto& st = w.plan.steps[k];
    const std::size_t i = static_cast<std::size_t>(index(st.side));
    EXPECT_LE(std::abs(st.placement.z_m - z[i]), limits.max_step_up_m + 1e-9)
        << "step " << k << ": the swing foot changes height by " << st.placement.z_m - z[i] << " m";
    z[i] = st.placement.z_m;
  }
  EXPECT_TRUE(gait::hasHighRiser(w.plan, limits));
  const control::ControllerOptions c = scenarioControllerOptions(s, std::nullopt, &w.plan);
  EXPECT_FALSE(c.angular_momentum_task);
  EXPECT_TRUE(c.stairs_posture);
  // A scenario key still overrides the profile.
  Scenario with_key = s;
  with_key.controller.angular_momentum_task = true;
  EXPECT_TRUE(scenarioControllerOptions(with_key, std::nullopt, &w.plan).angular_momentum_task);
}

}  // namespace
