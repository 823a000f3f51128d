// The adult robot walks terrain from a ROUTE with DEFAULT options (no `controller:` keys) in the
// Bullet closed loop (issue 16): 15 cm stairs up and down, 10-degree ramps up and down
// (tests/scenario/data/adult/). What the scenario keys chose before comes from the robot profile's
// terrain gait and the footholds (meshes/adult/adult.profile.yaml, docs/SCENARIOS.md).
#include <gtest/gtest.h>

#include <cstdio>

#include "walk/gait/terrain_gait_options.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/scenario/route_planner.hpp"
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

// The 18 cm stairs walk with the step-up toe roll (HeelLiftOptions::step_up_rise_fraction): the
// trailing foot below a high riser rolls further over its toe line before it lifts off, so the COG
// stands higher above the upper foot (docs/SCENARIOS.md "18 cm stairs").
INSTANTIATE_TEST_SUITE_P(Routes, AdultTerrainWalk,
                         ::testing::Values("adult_stairs_route_15cm", "adult_ramps_route_10deg",
                                           "adult_stairs_route_18cm"));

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

// The route over the 18 cm stairs: every foot that waits below a riser keeps its leaning shank
// clear of the riser's edge (RoutePlannerOptions::stance_shank_lean_rad, 45 degrees about the
// ankle, 1.3 x the shank's front); one step up each riser (the feet meet on every tread).
TEST(AdultTerrainWalk, EighteenCentimetreStairsKeepTheStanceShankClearOfTheRiser) {
  const Scenario s = adultScenario("adult_stairs_route_18cm");
  const Model model = loadRobot(s.robot);
  const gait::GaitLimits limits = scenarioGaitLimits(s, model);
  ASSERT_NEAR(limits.shank_front_m, 0.05, 1e-6) << "the adult's shank box reaches 5 cm ahead of its axis";
  ASSERT_NEAR(limits.ankle_height_m, 0.08, 1e-6);
  const ScenarioWalk w = scenarioWalk(s, limits);
  const RoutePlannerOptions o;
  const double lean = o.stance_shank_lean_rad, r = (1.0 + o.stance_shank_margin_fraction) * limits.shank_front_m;
  const double toe_ahead_of_ankle = limits.foot_max_S.x() - limits.ankle_ahead_of_sole_m;
  // Risers at x = 0.55, 0.85, 1.15 m (18, 36, 54 cm): a foot standing below one, its toe closer
  // than the clearance, would fail the check.
  const std::array<double, 3> riser_x{0.55, 0.85, 1.15};
  int waiting = 0, high_step_ups = 0;
  std::array<double, 2> z{w.plan.initial_left->z_m, w.plan.initial_right->z_m};
  for (const auto& st : w.plan.steps) {
    const double ankle_x = st.placement.x_m + limits.ankle_ahead_of_sole_m;
    for (std::size_t k = 0; k < riser_x.size(); ++k) {
      const double riser_top = 0.18 * static_cast<double>(k + 1);
      const double h = riser_top - st.placement.z_m - limits.ankle_height_m;
      const double u = riser_x[k] - ankle_x;
      if (h <= 0.0 || u < 0.0 || u > toe_ahead_of_ankle + 0.2) continue;
      ++waiting;
      EXPECT_GE(u * std::cos(lean) - std::min(h, limits.shank_length_m * std::cos(lean)) * std::sin(lean), r - 5e-4)
          << "the " << sideName(st.side) << " foot at x " << st.placement.x_m << " m, toe "
          << riser_x[k] - ankle_x - toe_ahead_of_ankle << " m before the riser at " << riser_x[k];
    }
    const std::size_t i = static_cast<std::size_t>(index(st.side));
    if (st.placement.z_m - z[1 - i] > o.step_up_from_beside_fraction * limits.max_step_up_m) ++high_step_ups;
    z[i] = st.placement.z_m;
  }
  EXPECT_GE(waiting, 3);
  EXPECT_EQ(high_step_ups, 3);
}

// Where no placement keeps the shank clear (18 cm risers on treads of 0.26 m, wider than the
// route planner could walk around), the route is refused naming the riser and the limit.
TEST(AdultTerrainWalk, StairsTooShallowForTheShankAreRefusedNamingTheRiser) {
  Scenario s = adultScenario("adult_stairs_route_18cm");
  terrain::Terrain t;
  // Two treads of 0.26 m, then a 0.6 m landing with the goal on it.
  for (int k = 0; k < 3; ++k) {
    const double x0 = 0.55 + 0.26 * k, len = k < 2 ? 0.26 : 0.6, h = 0.18 * (k + 1);
    t.add(terrain::TerrainObject::box("st" + std::to_string(k + 1), {x0 + 0.5 * len, 0.0, 0.5 * h}, {len, 6.0, h}));
  }
  s.terrain = t;
  s.route->waypoints = {Waypoint{1.37, 0.0, 0.0}};
  const Model model = loadRobot(s.robot);
  const gait::GaitLimits limits = scenarioGaitLimits(s, model);
  try {
    (void)scenarioWalk(s, limits);
    FAIL() << "a route up 18 cm risers on 0.26 m treads must be refused";
  } catch (const std::exception& e) {
    const std::string what = e.what();
    std::printf("refused: %s\n", what.c_str());
    EXPECT_NE(what.find("shank"), std::string::npos) << what;
    EXPECT_NE(what.find("'st"), std::string::npos) << "names the riser: " << what;
  }
}

}  // namespace
