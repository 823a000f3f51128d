// The adult robot walks terrain from a ROUTE with DEFAULT options (no `controller:` keys) in the
// Bullet closed loop (issue 16): 15 cm stairs up and down, 10-degree ramps up and down
// (tests/scenario/data/adult/). What the scenario keys chose before comes from the robot profile's
// terrain gait and the footholds (meshes/adult/adult.profile.yaml, docs/SCENARIOS.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "walk/gait/gait_limits.hpp"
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
                                           "adult_stairs_route_18cm", "adult_block_65mm_route",
                                           "adult_ramp_down_15deg_route"));

// Down a 15.4-degree ramp the trailing foot is higher and the SSP's COG target sits over it, capped
// under the straight-leg COG height above the lowest ZMP of the SSP (and of the DSP after it, the
// stance sole tilted): the ZMP ahead of the tilted sole's centre is lower than the centre. Every
// sample keeps c_z - p_z within the robot's range (the campaign's envelope_adult index 27 was
// refused at 0.767 > 0.765 m); the ramps of 13.9 degrees (index 3) are planned too.
TEST(AdultTerrainWalk, SteepRampsDownKeepTheCogWithinTheStraightLegHeightAboveTheZmp) {
  const Scenario s = adultScenario("adult_ramp_down_15deg_route");
  const Model model = loadRobot(s.robot);
  const gait::GaitLimits limits = scenarioGaitLimits(s, model);
  // buildCogHeight checks c_z - p_z at every 10 ms and refuses the plan (PlanError) outside the range.
  ScenarioWalk w;
  ASSERT_NO_THROW(w = scenarioWalk(s, limits));
  double highest = 0.0;
  for (const gait::GaitSample& g : w.gait.samples) highest = std::max(highest, g.p_WCog.z() - g.p_WZmpRef.z());
  std::printf("highest c_z - p_z %.4f m (limit %.4f m)\n", highest, limits.max_cog_height_m);
  EXPECT_LE(highest, limits.max_cog_height_m);
  // envelope_adult index 3: 13.9 degrees up (0.236 m over 0.95 m), a landing, 13.4 degrees down.
  Scenario s3 = s;
  terrain::Terrain t;
  t.add(terrain::TerrainObject::ramp("o1", {1.255639, 0.0}, 0.951278, 1.2, 0.0, 0.236056));
  t.add(terrain::TerrainObject::box("o2", {1.978273, 0.0, 0.118028}, {0.493989, 1.2, 0.236056}));
  t.add(terrain::TerrainObject::ramp("o3", {2.724190, 0.0}, 0.997846, 1.2, 0.236056, 0.0));
  s3.terrain = t;
  s3.route->waypoints = {Waypoint{3.883113, 0.0, 0.0}};
  EXPECT_NO_THROW((void)scenarioWalk(s3, scenarioGaitLimits(s3, model)));
}

// A step down deeper than the profile's 0.05 x the leg (3.6 cm; step_down_edge_margin) lands with
// the high risers' wider edge margin: off a 6.5 cm block every landing heel keeps 5 mm + 0.08 foot
// lengths (2.4 cm) from the block's edge, not 5 mm (the campaign's envelope_adult index 0: its heel
// on the edge, the robot fell). The small robot's profile has no such key: only its high risers do.
TEST(AdultTerrainWalk, StepsDownOffABlockKeepTheProfilesWiderEdgeMargin) {
  const Scenario s = adultScenario("adult_block_65mm_route");
  const Model model = loadRobot(s.robot);
  const gait::GaitLimits limits = scenarioGaitLimits(s, model);
  ASSERT_NEAR(limits.wide_step_down_margin_min_drop_m, 0.05 * limits.leg_length_m, 1e-12);
  EXPECT_TRUE(std::isinf(gait::gaitLimitsFromModel(loadRobot("small")).wide_step_down_margin_min_drop_m));
  const ScenarioWalk w = scenarioWalk(s, limits);
  const RoutePlannerOptions o;
  const double margin = 0.005 + o.step_down_edge_margin_foot_lengths * limits.footLength();
  const double block_end_x = 0.993012 + 0.5 * 0.426023;
  int landings = 0;
  for (const auto& st : w.plan.steps) {
    if (st.placement.z_m > 0.01 || st.placement.x_m < block_end_x) continue;
    const double heel_x = st.placement.x_m + limits.foot_min_S.x();
    if (heel_x > block_end_x + 0.3) continue;  // far past the block
    ++landings;
    EXPECT_GE(heel_x - block_end_x, margin - 1e-3)
        << "the " << sideName(st.side) << " heel lands " << heel_x - block_end_x << " m past the block's edge";
  }
  EXPECT_GE(landings, 1);
}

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
