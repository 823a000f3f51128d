// Route planner: waypoints with headings -> footsteps on flat ground, turns, stairs and slopes,
// checked by the gait's own plan validation; unreachable routes are rejected with reasons.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "allocation_counter.hpp"
#include "robots.hpp"
#include "route_test_helpers.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/scenario/foothold.hpp"
#include "walk/scenario/route_planner.hpp"
#include "scenario_test_files.hpp"

using walk::test::shippedAndOpenScenarioFiles;

namespace walk::scenario {
namespace {

using test::feetAt;
using test::smallLimits;

const std::string kPlans = std::string(WALK_SOURCE_DIR) + "/scenarios/plans/";

const gait::GaitLimits& adultLimits() {
  static const gait::GaitLimits L = gait::gaitLimitsFromModel(walk::test::adultRobot());
  return L;
}

gait::PlanDefaults smallTiming() {
  gait::PlanDefaults t;
  t.step_time_s = 0.5;
  t.dsp_time_s = 0.1;
  t.swing_height_m = 0.015;
  return t;
}

gait::CogHeightSpec cog(gait::CogHeightMode mode, double h) {
  gait::CogHeightSpec c;
  c.mode = mode;
  c.height_m = h;
  return c;
}

Eigen::Vector2d finalMiddle(const gait::FootstepPlan& plan) {
  gait::FootPlacement l = *plan.initial_left, r = *plan.initial_right;
  for (const auto& s : plan.steps) (s.side == Side::Left ? l : r) = s.placement;
  return {0.5 * (l.x_m + r.x_m), 0.5 * (l.y_m + r.y_m)};
}

// Every step against the planner's limits and the plan validation of the gait.
void expectValidPlan(const gait::FootstepPlan& plan, const gait::GaitLimits& L, const RoutePlanner& planner) {
  ASSERT_NO_THROW(gait::validatePlan(plan, L));
  test::expectStepsWithinLimits(plan, L, planner.resolveLimits({}));
}

TEST(RoutePlanner, FlatStraightAlternatesWithinTheStepLength) {
  const RoutePlanner planner(smallLimits());
  const StepLimits lim = planner.resolveLimits({});
  EXPECT_NEAR(lim.step_length_m, 0.25 * smallLimits().leg_length_m, 1e-12);
  Route route;
  route.waypoints = {{0.5, 0.0, 0.0}};
  const auto feet = feetAt(0, 0, 0, lim.foot_separation_m);
  const auto plan = planner.planFootsteps(route, feet, terrain::Terrain(), smallTiming(),
                                          cog(gait::CogHeightMode::constant, 0.19));
  expectValidPlan(plan, smallLimits(), planner);
  // 0.5 m at <= 0.051 m per step: 10 increments + the closing step.
  EXPECT_EQ(plan.steps.size(), 11u);
  for (std::size_t i = 1; i < plan.steps.size(); ++i) EXPECT_NE(plan.steps[i].side, plan.steps[i - 1].side);
  EXPECT_NEAR((finalMiddle(plan) - Eigen::Vector2d(0.5, 0.0)).norm(), 0.0, 1e-9);
  // The gait generator accepts it (reach cap, COG height, swing).
  EXPECT_NO_THROW(gait::GaitGenerator(smallLimits()).generate(plan));
}

TEST(RoutePlanner, TurnsNinetyDegreesOnTheSpot) {
  const RoutePlanner planner(smallLimits());
  Route route;
  route.waypoints = {{0.0, 0.0, std::numbers::pi / 2}};
  const auto feet = feetAt(0, 0, 0, planner.resolveLimits({}).foot_separation_m);
  const auto plan = planner.planFootsteps(route, feet, terrain::Terrain(), smallTiming(),
                                          cog(gait::CogHeightMode::constant, 0.19));
  expectValidPlan(plan, smallLimits(), planner);
  EXPECT_EQ(plan.steps.front().side, Side::Left);  // the left foot opens a left turn
  EXPECT_NEAR(plan.steps.back().placement.yaw_rad, std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(finalMiddle(plan).norm(), 0.0, 1e-9);
  EXPECT_NO_THROW(gait::GaitGenerator(smallLimits()).generate(plan));
}

TEST(RoutePlanner, RouteWithTurnsFacesTheTravelDirection) {
  const RoutePlanner planner(adultLimits());
  Route route;
  route.waypoints = {{0.6, 0.0, 0.0}, {0.6, 0.6, std::numbers::pi / 2}, {0.0, 0.6, std::numbers::pi}};
  const auto feet = feetAt(0, 0, 0, planner.resolveLimits({}).foot_separation_m);
  gait::PlanDefaults t;
  t.step_time_s = 1.0;
  t.dsp_time_s = 0.2;
  t.swing_height_m = 0.04;
  const auto plan =
      planner.planFootsteps(route, feet, terrain::Terrain(), t, cog(gait::CogHeightMode::constant, 0.70));
  expectValidPlan(plan, adultLimits(), planner);
  EXPECT_NEAR((finalMiddle(plan) - Eigen::Vector2d(0.0, 0.6)).norm(), 0.0, 1e-9);
  EXPECT_NEAR(std::remainder(plan.steps.back().placement.yaw_rad - std::numbers::pi, 2 * std::numbers::pi), 0.0, 1e-9);
}

TEST(RoutePlanner, ShortSideStepIsHolonomic) {
  const RoutePlanner planner(smallLimits());
  Route route;
  route.waypoints = {{0.0, 0.08, 0.0}};
  const auto feet = feetAt(0, 0, 0, planner.resolveLimits({}).foot_separation_m);
  const auto plan = planner.planFootsteps(route, feet, terrain::Terrain(), smallTiming(),
                                          cog(gait::CogHeightMode::constant, 0.19));
  expectValidPlan(plan, smallLimits(), planner);
  EXPECT_EQ(plan.steps.front().side, Side::Left);  // moving left: the left foot leads
  for (const auto& s : plan.steps) EXPECT_NEAR(s.placement.yaw_rad, 0.0, 1e-12);
  EXPECT_NEAR((finalMiddle(plan) - Eigen::Vector2d(0.0, 0.08)).norm(), 0.0, 1e-9);
}

TEST(RoutePlanner, StairsFootholdsNeverStraddleAnEdge) {
  const gait::FootstepPlan stairs = gait::loadFootstepPlan(kPlans + "small_stairs.yaml");
  const RoutePlanner planner(smallLimits());
  Route route;
  route.waypoints = {{0.95, 0.0, 0.0}};
  const auto feet = feetAt(0.05, 0, 0, planner.resolveLimits({}).foot_separation_m);
  const auto plan = planner.planFootsteps(route, feet, stairs.terrain, smallTiming(),
                                          cog(gait::CogHeightMode::terrain, 0.19));
  expectValidPlan(plan, smallLimits(), planner);
  double top = 0.0;
  for (const auto& s : plan.steps) top = std::max(top, s.placement.z_m);
  EXPECT_NEAR(top, 0.09, 1e-9);  // it climbed onto the top tread
  EXPECT_NEAR(plan.steps.back().placement.z_m, 0.0, 1e-9);
  EXPECT_NEAR((finalMiddle(plan) - Eigen::Vector2d(0.95, 0.0)).norm(), 0.0, 1e-3);
}

TEST(RoutePlanner, AdultStairs) {
  const gait::FootstepPlan stairs = gait::loadFootstepPlan(kPlans + "adult_stairs.yaml");
  const RoutePlanner planner(adultLimits());
  Route route;
  double x_end = 0.0;
  for (const auto& o : stairs.terrain.objects()) x_end = std::max(x_end, o.center_xy_m.x() + o.half_size_m.x());
  route.waypoints = {{x_end + 0.3, 0.0, 0.0}};
  const auto feet = feetAt(stairs.initial_left ? stairs.initial_left->x_m : 0.0, 0, 0,
                           planner.resolveLimits({}).foot_separation_m);
  gait::PlanDefaults t;
  t.step_time_s = 1.1;
  t.dsp_time_s = 0.25;
  t.swing_height_m = 0.04;
  const auto plan =
      planner.planFootsteps(route, feet, stairs.terrain, t, cog(gait::CogHeightMode::terrain, 0.70));
  expectValidPlan(plan, adultLimits(), planner);
  double top = 0.0;
  for (const auto& s : plan.steps) top = std::max(top, s.placement.z_m);
  EXPECT_GT(top, 0.2);
}

TEST(RoutePlanner, SlopeFootholdsFollowTheRamp) {
  const gait::FootstepPlan slope = gait::loadFootstepPlan(kPlans + "small_slope_10deg.yaml");
  const RoutePlanner planner(smallLimits());
  Route route;
  route.waypoints = {{0.75, 0.0, 0.0}};
  const auto feet = feetAt(0.0, 0, 0, planner.resolveLimits({}).foot_separation_m);
  const auto plan = planner.planFootsteps(route, feet, slope.terrain, smallTiming(),
                                          cog(gait::CogHeightMode::terrain, 0.19));
  expectValidPlan(plan, smallLimits(), planner);
  int on_ramp = 0;
  for (const auto& s : plan.steps) {
    const auto sup = slope.terrain.supportUnder(s.placement.x_m, s.placement.y_m);
    on_ramp += sup.object == 0;
  }
  EXPECT_GE(on_ramp, 4);
  EXPECT_NEAR(plan.steps.back().placement.z_m, slope.terrain.groundHeight(0.75, 0.0), 1e-9);
  EXPECT_NO_THROW(gait::GaitGenerator(smallLimits()).generate(plan));
}

TEST(RoutePlanner, UnreachableRouteIsRejectedWithTheReason) {
  // A 0.2 m wall wider than the searched region (a 1 m wide one is walked around:
  // test_footstep_search.cpp).
  terrain::Terrain wall;
  wall.add(terrain::TerrainObject::box("wall", {0.4, 0.0, 0.1}, {0.3, 4.0, 0.2}));
  const RoutePlanner planner(smallLimits());
  Route route;
  route.waypoints = {{0.15, 0.0, 0.0}, {0.8, 0.0, 0.0}};
  const auto feet = feetAt(0, 0, 0, planner.resolveLimits({}).foot_separation_m);
  try {
    planner.planFootsteps(route, feet, wall, smallTiming(), cog(gait::CogHeightMode::terrain, 0.19));
    FAIL() << "accepted a route over a 0.2 m wall";
  } catch (const RouteError& e) {
    const std::string m = e.what();
    EXPECT_EQ(e.waypoint, 1) << m;
    EXPECT_NE(m.find("route: waypoint 1 (x 0.800, y 0.000, yaw 0.000): unreachable: 'wall', "), std::string::npos) << m;
    EXPECT_NE(m.find("step-height limit"), std::string::npos) << m;
  }
  Route nan_route;
  nan_route.waypoints = {{NAN, 0.0, 0.0}};
  EXPECT_THROW(planner.planFootsteps(nan_route, feet, wall, smallTiming(), cog(gait::CogHeightMode::terrain, 0.19)),
               RouteError);
}

TEST(RoutePlanner, GapWiderThanTheReachIsRejected) {
  // A pit: platforms 0.1 m up either side of a 0.3 m gap, deeper than the robot steps.
  terrain::Terrain t;
  t.add(terrain::TerrainObject::box("near", {0.0, 0.0, 0.05}, {0.4, 1.0, 0.1}));
  t.add(terrain::TerrainObject::box("far", {0.7, 0.0, 0.05}, {0.4, 1.0, 0.1}));
  const RoutePlanner planner(smallLimits());
  Route route;
  route.waypoints = {{0.7, 0.0, 0.0}};
  const auto feet = feetAt(0, 0, 0, planner.resolveLimits({}).foot_separation_m, 0.1);
  try {
    planner.planFootsteps(route, feet, t, smallTiming(), cog(gait::CogHeightMode::terrain, 0.19));
    FAIL();
  } catch (const RouteError& e) {
    EXPECT_NE(std::string(e.what()).find("no foothold"), std::string::npos) << e.what();
  }
}

TEST(RoutePlanner, PlanDoesNotAllocateIntoAReservedVector) {
  const gait::FootstepPlan stairs = gait::loadFootstepPlan(kPlans + "small_stairs.yaml");
  const RoutePlanner planner(smallLimits());
  const std::vector<Waypoint> wps = {{0.95, 0.0, 0.0}, {0.95, 0.3, 1.57}};
  RouteRequest req;
  req.feet = feetAt(0.05, 0, 0, planner.resolveLimits({}).foot_separation_m);
  req.waypoints = wps;
  std::vector<gait::FootstepPlanStep> steps;
  steps.reserve(256);
  planner.plan(req, stairs.terrain, steps);
  ASSERT_GT(steps.size(), 10u);
  const long n = walk::test::allocationsDuring([&] { planner.plan(req, stairs.terrain, steps); });
  EXPECT_EQ(n, 0);
}

TEST(Foothold, StraddlingAnEdgeIsReportedWithTheCorner) {
  terrain::Terrain t;
  t.add(terrain::TerrainObject::box("step", {0.25, 0.0, 0.015}, {0.2, 0.4, 0.03}));
  const auto& L = smallLimits();
  // Sole frame at x = 0.12: the foot spans about [0.08, 0.18], the step starts at 0.15.
  const FootholdFit fit = fitFoothold(t, L, Side::Left, 0.12, 0.04, 0.0);
  EXPECT_FALSE(fit.ok);
  EXPECT_EQ(fit.bad_object, 0);
  EXPECT_NEAR(fit.height_mismatch_m, 0.03, 1e-9);
  EXPECT_NE(std::string(footSampleName(fit.bad_sample)).find("front"), std::string::npos);
  const FootholdFit on = fitFoothold(t, L, Side::Left, 0.22, 0.04, 0.0);
  EXPECT_TRUE(on.ok);
  EXPECT_NEAR(on.z_m, 0.03, 1e-12);
}

// The toe may reach GaitLimits::max_toe_overhang_m beyond an edge over a drop deeper than
// toe_overhang_min_drop_m (small: 0.02 m over more than 3.7 cm), never farther, never over a
// shallower drop and never into a higher object; the plan validation accepts the same foothold.
TEST(Foothold, TheToeReachesOverAHighDropOnly) {
  const auto& L = smallLimits();
  ASSERT_NEAR(L.max_toe_overhang_m, 0.2 * L.footLength(), 1e-12);
  ASSERT_NEAR(L.toe_overhang_min_drop_m, 0.6 * L.max_step_up_m, 1e-12);
  const double toe = L.foot_max_S.x();
  auto ledge = [](double h) {
    terrain::Terrain t;
    t.add(terrain::TerrainObject::box("ledge", {-0.25, 0.0, 0.5 * h}, {0.5, 0.4, h}));  // edge at x = 0
    return t;
  };
  const terrain::Terrain high = ledge(0.045), low = ledge(0.03);
  const double ov = L.max_toe_overhang_m, drop = L.toe_overhang_min_drop_m;
  // The toe 15 mm beyond the edge of a 4.5 cm ledge: fits with the overhang, not without.
  const double x = 0.015 - toe;
  EXPECT_TRUE(fitFoothold(high, L, Side::Left, x, 0.04, 0.0, 1e-3, 0.005, ov, drop).ok);
  EXPECT_FALSE(fitFoothold(high, L, Side::Left, x, 0.04, 0.0, 1e-3, 0.005).ok);
  // Beyond the overhang, or over a 3 cm ledge: the front corner straddles the edge.
  const FootholdFit far = fitFoothold(high, L, Side::Left, ov + 0.003 - toe, 0.04, 0.0, 1e-3, 0.005, ov, drop);
  EXPECT_FALSE(far.ok);
  EXPECT_NE(std::string(footSampleName(far.bad_sample)).find("front"), std::string::npos);
  EXPECT_FALSE(fitFoothold(low, L, Side::Left, x, 0.04, 0.0, 1e-3, 0.005, ov, drop).ok);
  // Never into a higher object: a riser ahead of the toe.
  terrain::Terrain up;
  up.add(terrain::TerrainObject::box("riser", {0.25, 0.0, 0.0225}, {0.5, 0.4, 0.045}));  // from x = 0
  EXPECT_FALSE(fitFoothold(up, L, Side::Left, x, 0.04, 0.0, 1e-3, 0.005, ov, drop).ok);
  // The gait's plan validation takes the same foothold on the ledge, and refuses it 3 mm farther.
  gait::FootstepPlan plan;
  plan.robot = L.robot;
  plan.terrain = high;
  plan.initial_left = gait::FootPlacement{x, 0.04, 0.045, 0.0};
  plan.initial_right = gait::FootPlacement{x - 0.05, -0.04, 0.045, 0.0};
  plan.cog_height = cog(gait::CogHeightMode::terrain, 0.19);
  plan.steps.push_back({Side::Right, gait::FootPlacement{x, -0.04, 0.045, 0.0}});
  EXPECT_NO_THROW(gait::validatePlan(plan, L));
  plan.steps.back().placement.x_m = ov + 0.003 - toe;
  EXPECT_THROW(gait::validatePlan(plan, L), gait::PlanError);
}

}  // namespace
}  // namespace walk::scenario

namespace walk::scenario {
namespace {

// Every shipped route scenario plans and its gait is accepted by the gait generator (validation,
// COG height, reach); the first simulation's COG dips under the overhead block.
TEST(RoutePlanner, ShippedRouteScenariosGenerateGaits) {
  int routes = 0;
  for (const std::string& f : shippedAndOpenScenarioFiles()) {
    const Scenario s = loadScenario(f);
    if (!s.route) continue;
    SCOPED_TRACE(f);
    ++routes;
    const gait::GaitLimits& L = s.robot == "small" ? smallLimits() : adultLimits();
    const RoutePlanner planner(L);
    const auto feet = feetAt(s.start.x_m, s.start.y_m, s.start.yaw_rad, planner.resolveLimits({}).foot_separation_m);
    gait::FootstepPlan plan;
    ASSERT_NO_THROW(plan = planner.planFootsteps(*s.route, feet, s.terrain, *s.timing, *s.cog_height));
    ASSERT_NO_THROW(gait::validatePlan(plan, L));
    gait::GaitTrajectory gait;
    ASSERT_NO_THROW(gait = gait::GaitGenerator(L).generate(plan));
    if (s.name == "small_first_sim") {
      const terrain::TerrainObject* beam = s.terrain.find("beam");
      ASSERT_NE(beam, nullptr);
      double min_cz = 1.0;
      for (const auto& g : gait.samples) {
        if (std::abs(g.p_WCog.x() - beam->center_xy_m.x()) < beam->half_size_m.x()) {
          min_cz = std::min(min_cz, g.p_WCog.z());
          EXPECT_LT(g.p_WCog.z() + L.top_above_cog_m, beam->bottom_z_m);  // the head passes under it
        }
      }
      EXPECT_LT(min_cz, 0.19 - 0.004);
      EXPECT_NEAR(gait.samples.back().p_WCog.z() - 0.03, 0.19, 0.02);  // back up, on the 3 cm block
    }
  }
  EXPECT_GE(routes, 5);
}

}  // namespace
}  // namespace walk::scenario
