// Route planner with the footstep search (issue 17): routes at 0, 30, 45 and 90 degrees onto and
// over blocks, mats, stairs and platforms are planned (every step checked by the gait's plan
// validation and the foothold fit); a representative subset and a dog-leg between blocks are
// walked in Bullet; goals behind or inside a wall, or past a bar too low to pass under, are
// "unreachable" naming the object.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <memory>
#include <numbers>
#include <sstream>
#include <thread>
#include <vector>

#include "robots.hpp"
#include "route_test_helpers.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/scenario/foothold.hpp"
#include "walk/scenario/route_planner.hpp"
#include "walk/scenario/scenario_run.hpp"

namespace walk::scenario {
namespace {

using test::feetAt;
using test::smallLimits;


gait::PlanDefaults smallTiming() {
  gait::PlanDefaults t;
  t.step_time_s = 0.6;
  t.dsp_time_s = 0.15;
  t.swing_height_m = 0.02;
  return t;
}

gait::CogHeightSpec terrainCog() {
  gait::CogHeightSpec c;
  c.mode = gait::CogHeightMode::terrain;
  c.height_m = 0.19;
  return c;
}

Eigen::Vector2d finalMiddle(const gait::FootstepPlan& plan) {
  gait::FootPlacement l = *plan.initial_left, r = *plan.initial_right;
  for (const auto& s : plan.steps) (s.side == Side::Left ? l : r) = s.placement;
  return {0.5 * (l.x_m + r.x_m), 0.5 * (l.y_m + r.y_m)};
}

// Every step: the sole on one support plane, z on the terrain, within the planner's limits, and
// the whole plan accepted by the gait's validation and generated. gait_refuses: a known case the
// gait generator still refuses (asserted, so that a fix shows up here).
void expectValidPlan(const gait::FootstepPlan& plan, const gait::GaitLimits& L, const RoutePlanner& planner,
                     const char* gait_refuses = nullptr) {
  const StepLimits lim = planner.resolveLimits({});
  ASSERT_NO_THROW(gait::validatePlan(plan, L));
  test::expectStepsWithinLimits(plan, L, lim, lim.edge_margin_m - 1e-9);
  try {
    (void)gait::GaitGenerator(L).generate(plan);
    EXPECT_EQ(gait_refuses, nullptr) << "the gait now generates this plan: drop it from the known refusals";
  } catch (const std::exception& e) {
    if (gait_refuses != nullptr && std::string(e.what()).find(gait_refuses) != std::string::npos) return;
    std::string steps;
    for (const auto& st : plan.steps)
      steps += std::string(st.side == Side::Left ? "L" : "R") + "(" + std::to_string(st.placement.x_m) + "," +
               std::to_string(st.placement.y_m) + "," + std::to_string(st.placement.z_m) + "," +
               std::to_string(st.placement.yaw_rad) + ") ";
    ADD_FAILURE() << e.what() << "\n" << steps;
  }
}

// The steps the gait and the controller walk (flat ground): no step longer than the step length;
// a foot turned from the stance foot's heading only when it turns on the spot (it lands within
// half the foot separation x sin(turn) + 1 mm of the stance foot's line across; the two steps to
// the goal's exact footholds excepted, within the step length); the feet never
// more than one turn step apart; across the stance foot within the side step of the separation.
void expectWalkedShape(const gait::FootstepPlan& plan, const StepLimits& lim) {
  gait::FootPlacement feet[2] = {*plan.initial_left, *plan.initial_right};
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const auto& st = plan.steps[i];
    const gait::FootPlacement& g = feet[index(otherSide(st.side))];
    SCOPED_TRACE("step " + std::to_string(i) + " to (" + std::to_string(st.placement.x_m) + ", " +
                 std::to_string(st.placement.y_m) + ", " + std::to_string(st.placement.yaw_rad) + ") from the stance (" +
                 std::to_string(g.x_m) + ", " + std::to_string(g.y_m) + ", " + std::to_string(g.yaw_rad) + ")");
    const double c = std::cos(g.yaw_rad), sn = std::sin(g.yaw_rad);
    const double ex = st.placement.x_m - g.x_m, ey = st.placement.y_m - g.y_m;
    const double fwd = c * ex + sn * ey;
    const double lat = (st.side == Side::Left ? 1.0 : -1.0) * (-sn * ex + c * ey);
    const double dyaw = std::remainder(st.placement.yaw_rad - g.yaw_rad, 2 * std::numbers::pi);
    EXPECT_LE(fwd, lim.step_length_m + 1e-9);
    EXPECT_LE(std::abs(dyaw), lim.turn_step_rad + 1e-9);
    EXPECT_LE(std::abs(lat - lim.foot_separation_m), lim.side_step_m + 1e-9);
    if (std::abs(dyaw) > 1e-9 && i + 2 < plan.steps.size()) {  // the last two: the goal stance's exact places
      EXPECT_LE(std::abs(fwd), 0.5 * lim.foot_separation_m * std::sin(lim.turn_step_rad) + 1e-3) << "turned while walking";
    }
    feet[index(st.side)] = st.placement;
  }
}

// A scene in its own frame (the object rises along +x, its front edge at x = 0, 0.5 m wide),
// turned by scene_yaw about the origin into the world.
struct Scene {
  std::string name;
  std::vector<terrain::TerrainObject> objects;  // object frame
  double onto_x = 0.0;                          // a goal on top
  double over_x = 0.0;                          // a goal past it
  double top_z = 0.0;
};

terrain::TerrainObject block(const std::string& id, double x0, double x1, double top, double width = 0.5) {
  return terrain::TerrainObject::box(id, {0.5 * (x0 + x1), 0.0, 0.5 * top}, {x1 - x0, width, top});
}

std::vector<Scene> scenes() {
  std::vector<Scene> s;
  s.push_back({"block", {block("block", 0.0, 0.30, 0.02)}, 0.15, 0.50, 0.02});
  s.push_back({"mat", {block("mat", 0.0, 0.40, 0.01)}, 0.20, 0.60, 0.01});
  s.push_back({"stairs",
               {block("stair_1", 0.0, 0.12, 0.03), block("stair_2", 0.12, 0.24, 0.06), block("landing", 0.24, 0.48, 0.09),
                block("stair_down_2", 0.48, 0.60, 0.06), block("stair_down_1", 0.60, 0.72, 0.03)},
               0.36, 0.92, 0.09});
  s.push_back({"platform", {block("platform", 0.0, 0.60, 0.04, 0.6)}, 0.30, 0.80, 0.04});
  return s;
}

Eigen::Vector2d rot(double yaw, const Eigen::Vector2d& p) {
  return {std::cos(yaw) * p.x() - std::sin(yaw) * p.y(), std::sin(yaw) * p.x() + std::cos(yaw) * p.y()};
}

terrain::Terrain sceneTerrain(const Scene& sc, double scene_yaw) {
  terrain::Terrain t;
  for (terrain::TerrainObject o : sc.objects) {
    o.center_xy_m = rot(scene_yaw, o.center_xy_m);
    o.yaw_rad += scene_yaw;
    t.add(o);
  }
  return t;
}

// The start 0.45 m from the middle of the front edge, approaching at `approach_deg` to the
// scene's axis, facing the edge.
struct Trip {
  Eigen::Vector2d start;
  double start_yaw;
  Eigen::Vector2d goal;
  double goal_yaw;
};

Trip trip(const Scene& sc, double scene_yaw, double approach_deg, bool over) {
  const double a = approach_deg * std::numbers::pi / 180.0;
  Trip t;
  t.start = rot(scene_yaw, Eigen::Vector2d(-0.45 * std::cos(a), -0.45 * std::sin(a)));
  t.start_yaw = scene_yaw + a;
  t.goal = rot(scene_yaw, Eigen::Vector2d(over ? sc.over_x : sc.onto_x, 0.0));
  t.goal_yaw = scene_yaw;
  return t;
}

TEST(FootstepSearch, RoutesAtAnyAngleOntoAndOverBlocksMatsStairsAndPlatforms) {
  const RoutePlanner planner(smallLimits());
  const double sep = planner.resolveLimits({}).foot_separation_m;
  for (const Scene& sc : scenes()) {
    for (double scene_yaw : {0.0, 0.4}) {
      const terrain::Terrain t = sceneTerrain(sc, scene_yaw);
      for (double deg : {0.0, 30.0, 45.0, 90.0}) {
        for (bool over : {false, true}) {
          SCOPED_TRACE(sc.name + (over ? " over" : " onto") + " at " + std::to_string(int(deg)) + " deg, scene yaw " +
                       std::to_string(scene_yaw));
          const Trip tr = trip(sc, scene_yaw, deg, over);
          Route route;
          route.waypoints = {{tr.goal.x(), tr.goal.y(), tr.goal_yaw}};
          gait::FootstepPlan plan;
          // Every case is planned (onto the stairs' landing at 90 degrees too, since the second
          // open list: it was not found within the budget before).
          try {
            plan = planner.planFootsteps(route, feetAt(tr.start.x(), tr.start.y(), tr.start_yaw, sep), t, smallTiming(),
                                         terrainCog());
          } catch (const RouteError& e) {
            ADD_FAILURE() << e.what();
            continue;
          }
          expectValidPlan(plan, smallLimits(), planner);
          EXPECT_LT((finalMiddle(plan) - tr.goal).norm(), 1e-6);
          if (!over) {
            EXPECT_NEAR(plan.steps.back().placement.z_m, sc.top_z, 1e-9);
          }
        }
      }
    }
  }
}

TEST(FootstepSearch, ScatteredBlocksUnderOneFootArePlanned) {
  // Blocks of 1 and 2 cm scattered across the path: footholds go on them wholly or beside them.
  terrain::Terrain t;
  t.add(terrain::TerrainObject::box("low_left", {0.25, 0.05, 0.005}, {0.12, 0.10, 0.01}));
  t.add(terrain::TerrainObject::box("low_right", {0.40, -0.06, 0.01}, {0.10, 0.09, 0.02}, 0.5));
  t.add(terrain::TerrainObject::box("chip", {0.55, 0.02, 0.0075}, {0.07, 0.07, 0.015}, 0.8));
  const RoutePlanner planner(smallLimits());
  const double sep = planner.resolveLimits({}).foot_separation_m;
  Route route;
  route.waypoints = {{0.8, 0.0, 0.0}};
  const gait::FootstepPlan plan = planner.planFootsteps(route, feetAt(0, 0, 0, sep), t, smallTiming(), terrainCog());
  expectValidPlan(plan, smallLimits(), planner);
  EXPECT_LT((finalMiddle(plan) - Eigen::Vector2d(0.8, 0.0)).norm(), 1e-6);
}

TEST(FootstepSearch, GoalBehindAWallIsUnreachableNamingTheWall) {
  // A 0.5 m wall across the whole searched region.
  terrain::Terrain t;
  t.add(terrain::TerrainObject::box("wall", {0.4, 0.0, 0.25}, {0.1, 4.0, 0.5}));
  const RoutePlanner planner(smallLimits());
  const double sep = planner.resolveLimits({}).foot_separation_m;
  Route route;
  route.waypoints = {{0.7, 0.0, 0.0}};
  try {
    planner.planFootsteps(route, feetAt(0, 0, 0, sep), t, smallTiming(), terrainCog());
    FAIL() << "a goal behind a 0.5 m wall was planned";
  } catch (const RouteError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("route: waypoint 0 (x 0.700, y 0.000, yaw 0.000): unreachable: 'wall', "), std::string::npos) << m;
    EXPECT_EQ(e.obstacle, "wall");
    // Refused by the coarse reachability check at once: no expansion, neither the budget nor the
    // wall-clock guard.
    EXPECT_TRUE(e.search_cut_off) << m;
    EXPECT_FALSE(e.search_budget_spent) << m;
    EXPECT_FALSE(e.search_wall_guard) << m;
    EXPECT_EQ(e.search_expansions, 0) << m;
    EXPECT_NE(m.find("'wall', it cuts the goal off from the start: its top (0.500 m) is more than the robot's "
                     "step-height limit"),
              std::string::npos)
        << m;
  }
}

TEST(FootstepSearch, GoalOnTopOfAWallIsUnreachableNamingTheWall) {
  terrain::Terrain t;
  t.add(terrain::TerrainObject::box("wall", {0.6, 0.0, 0.25}, {0.4, 0.4, 0.5}));
  const RoutePlanner planner(smallLimits());
  Route route;
  route.waypoints = {{0.6, 0.0, 0.0}};
  try {
    planner.planFootsteps(route, feetAt(0, 0, 0, planner.resolveLimits({}).foot_separation_m), t, smallTiming(),
                          terrainCog());
    FAIL();
  } catch (const RouteError& e) {
    const std::string m = e.what();
    // On top of a 0.5 m block: no step leads up there.
    EXPECT_NE(m.find("unreachable: 'wall', "), std::string::npos) << m;
    EXPECT_NE(m.find("step-height limit"), std::string::npos) << m;
    EXPECT_EQ(e.obstacle, "wall");
  }
}

TEST(FootstepSearch, ShortWallIsWalkedAround) {
  terrain::Terrain t;
  t.add(terrain::TerrainObject::box("wall", {0.4, 0.0, 0.25}, {0.1, 0.4, 0.5}));
  const RoutePlanner planner(smallLimits());
  Route route;
  route.waypoints = {{0.8, 0.0, 0.0}};
  const gait::FootstepPlan plan = planner.planFootsteps(
      route, feetAt(0, 0, 0, planner.resolveLimits({}).foot_separation_m), t, smallTiming(), terrainCog());
  expectValidPlan(plan, smallLimits(), planner);
  for (const auto& s : plan.steps) EXPECT_NEAR(s.placement.z_m, 0.0, 1e-12);
  EXPECT_LT((finalMiddle(plan) - Eigen::Vector2d(0.8, 0.0)).norm(), 1e-6);
  expectWalkedShape(plan, planner.resolveLimits({}));
}

TEST(FootstepSearch, BarTooLowToPassUnderIsAvoidedOrUnreachable) {
  const gait::GaitLimits& L = smallLimits();
  const RoutePlanner planner(L);
  const double sep = planner.resolveLimits({}).foot_separation_m;
  // Underside 5 cm below what the robot needs (minimum COG height + head room).
  const double underside = L.min_cog_height_m + L.top_above_cog_m - 0.05;
  Route route;
  route.waypoints = {{0.7, 0.0, 0.0}};
  {
    terrain::Terrain t;  // spans the searched region
    t.add(terrain::TerrainObject::box("bar", {0.35, 0.0, underside + 0.05}, {0.05, 4.0, 0.1}, 0.0,
                                      terrain::ObjectType::overhead));
    try {
      planner.planFootsteps(route, feetAt(0, 0, 0, sep), t, smallTiming(), terrainCog());
      FAIL();
    } catch (const RouteError& e) {
      EXPECT_EQ(e.obstacle, "bar") << e.what();
      EXPECT_NE(std::string(e.what()).find("pass under it"), std::string::npos) << e.what();
    }
  }
  {
    terrain::Terrain t;  // a short bar: walked around, the body never under it
    t.add(terrain::TerrainObject::box("bar", {0.35, 0.0, underside + 0.05}, {0.05, 0.16, 0.1}, 0.0,
                                      terrain::ObjectType::overhead));
    const gait::FootstepPlan plan = planner.planFootsteps(route, feetAt(0, 0, 0, sep), t, smallTiming(), terrainCog());
    expectValidPlan(plan, L, planner);
    for (const auto& s : plan.steps) EXPECT_FALSE(t.objects()[0].contains(s.placement.x_m, s.placement.y_m));
  }
  {
    // High enough: passed under on the straight line. Above what the robot needs and above its
    // capability envelope's lowest overhead clearance (the profile's measured value, if higher).
    const double bottom = std::max(underside + 0.07, L.envelope.min_overhead_clearance_m + 0.02);
    terrain::Terrain t;
    t.add(terrain::TerrainObject::box("bar", {0.35, 0.0, bottom + 0.05}, {0.05, 4.0, 0.1}, 0.0,
                                      terrain::ObjectType::overhead));
    const gait::FootstepPlan plan = planner.planFootsteps(route, feetAt(0, 0, 0, sep), t, smallTiming(), terrainCog());
    expectValidPlan(plan, L, planner);
    for (const auto& s : plan.steps) EXPECT_NEAR(s.placement.y_m, s.side == Side::Left ? sep / 2 : -sep / 2, 1e-9);
  }
}

// ---- terrain edited while walking (offline; over DDS: tests/server/test_server_replan_terrain.cpp)

// The feet after the first n steps of a plan.
std::array<gait::FootPlacement, 2> feetAfter(const gait::FootstepPlan& plan, std::size_t n) {
  std::array<gait::FootPlacement, 2> f{*plan.initial_left, *plan.initial_right};
  for (std::size_t i = 0; i < n && i < plan.steps.size(); ++i) f[index(plan.steps[i].side)] = plan.steps[i].placement;
  return f;
}

TEST(FootstepSearch, StairRaisedByOneCentimetreWhileWalkingIsReplannedOntoTheHigherTop) {
  terrain::Terrain t;
  t.add(t.rested(terrain::TerrainObject::box("stair", {0.45, 0.0, 0.01}, {0.30, 0.50, 0.02})));
  const RoutePlanner planner(smallLimits());
  const double sep = planner.resolveLimits({}).foot_separation_m;
  Route route;
  route.waypoints = {{0.48, 0.0, 0.0}};
  const gait::FootstepPlan before = planner.planFootsteps(route, feetAt(0, 0, 0, sep), t, smallTiming(), terrainCog());
  EXPECT_NEAR(before.steps.back().placement.z_m, 0.02, 1e-9);
  // Two steps walked, then the stair's top raised by 1 cm (as the server's `terrain move`).
  const auto feet = feetAfter(before, 2);
  t.replace(t.moved("stair", {0.0, 0.0, 0.01}));
  ASSERT_NEAR(t.find("stair")->bottom_z_m, 0.0, 1e-12);
  const gait::FootstepPlan after = planner.planFootsteps(route, feet, t, smallTiming(), terrainCog());
  expectValidPlan(after, smallLimits(), planner);
  const auto end = feetAfter(after, after.steps.size());
  EXPECT_NEAR(end[0].z_m, 0.03, 1e-9);
  EXPECT_NEAR(end[1].z_m, 0.03, 1e-9);
  EXPECT_LT((finalMiddle(after) - Eigen::Vector2d(0.48, 0.0)).norm(), 1e-6);
}

TEST(FootstepSearch, OverheadBarLoweredWhileWalkingIsRefusedNamingItOrWalkedAround) {
  const gait::GaitLimits& L = smallLimits();
  const RoutePlanner planner(L);
  const double sep = planner.resolveLimits({}).foot_separation_m;
  Route route;
  route.waypoints = {{0.70, 0.0, 0.0}};
  for (double width : {4.0, 0.16}) {
    SCOPED_TRACE("bar " + std::to_string(width) + " m long");
    terrain::Terrain t;  // 1.2 m up, far above the robot, then lowered by 0.95 m (as over DDS)
    t.add(terrain::TerrainObject::box("bar", {0.40, 0.0, 1.25}, {0.05, width, 0.1}, 0.0, terrain::ObjectType::overhead));
    const gait::FootstepPlan before = planner.planFootsteps(route, feetAt(0, 0, 0, sep), t, smallTiming(), terrainCog());
    const auto feet = feetAfter(before, 2);
    t.replace(t.moved("bar", {0.0, 0.0, -0.95}));
    if (width > 1.0) {
      try {
        planner.planFootsteps(route, feet, t, smallTiming(), terrainCog());
        FAIL() << "planned under a bar lower than the robot";
      } catch (const RouteError& e) {
        EXPECT_EQ(e.obstacle, "bar") << e.what();
        EXPECT_NE(std::string(e.what()).find("pass under it"), std::string::npos) << e.what();
      }
    } else {
      const gait::FootstepPlan after = planner.planFootsteps(route, feet, t, smallTiming(), terrainCog());
      expectValidPlan(after, L, planner);
      // Never under the bar: no underside within the head-room box of a stance.
      const auto& bar = *t.find("bar");
      for (const auto& st : after.steps) EXPECT_FALSE(bar.contains(st.placement.x_m, st.placement.y_m));
      EXPECT_LT((finalMiddle(after) - Eigen::Vector2d(0.70, 0.0)).norm(), 1e-6);
    }
  }
}

// ---- determinism and budgets ----------------------------------------------------------------

// The plans of a searched route and a refused one, on a quiet process and with two threads
// spinning beside it (load): the search stops on counts, so both are the same bit for bit.
std::string planOrRefusal(const RoutePlanner& planner, const terrain::Terrain& t, const Route& route) {
  const double sep = planner.resolveLimits({}).foot_separation_m;
  try {
    const gait::FootstepPlan plan = planner.planFootsteps(route, feetAt(0, 0, 0, sep), t, smallTiming(), terrainCog());
    std::ostringstream o;
    o.precision(17);
    for (const auto& st : plan.steps)
      o << (st.side == Side::Left ? 'L' : 'R') << st.placement.x_m << ',' << st.placement.y_m << ','
        << st.placement.z_m << ',' << st.placement.yaw_rad << ';';
    return o.str();
  } catch (const RouteError& e) {
    return std::string("refused: ") + e.what();
  }
}

TEST(FootstepSearch, SameRequestGivesTheSamePlanUnderLoad) {
  const RoutePlanner planner(smallLimits());
  terrain::Terrain around;  // searched: the short wall walked around
  around.add(terrain::TerrainObject::box("wall", {0.4, 0.0, 0.25}, {0.1, 0.4, 0.5}));
  terrain::Terrain behind;  // refused: the wall across the region
  behind.add(terrain::TerrainObject::box("wall", {0.4, 0.0, 0.25}, {0.1, 4.0, 0.5}));
  Route route;
  route.waypoints = {{0.8, 0.0, 0.0}};
  const std::string a0 = planOrRefusal(planner, around, route), b0 = planOrRefusal(planner, behind, route);
  ASSERT_EQ(a0.rfind("refused", 0), std::string::npos) << a0;
  ASSERT_EQ(b0.rfind("refused", 0), 0u) << b0;
  std::atomic<bool> stop{false};
  std::vector<std::thread> load;
  for (int k = 0; k < 2; ++k)
    load.emplace_back([&stop] {
      volatile double x = 1.0;
      while (!stop.load(std::memory_order_relaxed)) x = x * 1.0000001 + 1e-9;
    });
  std::string a1, b1;
  for (int rep = 0; rep < 2; ++rep) {
    a1 = planOrRefusal(planner, around, route);
    b1 = planOrRefusal(planner, behind, route);
    EXPECT_EQ(a1, a0);
    EXPECT_EQ(b1, b0);
  }
  stop = true;
  for (auto& th : load) th.join();
}

TEST(FootstepSearch, ExpansionBudgetAndWallClockGuardAreReportedApart) {
  terrain::Terrain t;
  t.add(terrain::TerrainObject::box("wall", {0.4, 0.0, 0.25}, {0.1, 0.4, 0.5}));
  Route route;
  route.waypoints = {{0.8, 0.0, 0.0}};
  {
    RoutePlannerOptions o;
    o.search_expansion_budget = 20;  // too few to get around the wall
    const RoutePlanner planner(smallLimits(), o);
    try {
      planner.planFootsteps(route, feetAt(0, 0, 0, planner.resolveLimits({}).foot_separation_m), t, smallTiming(),
                            terrainCog());
      FAIL() << "planned with 20 expansions";
    } catch (const RouteError& e) {
      const std::string m = e.what();
      EXPECT_TRUE(e.search_budget_spent) << m;
      EXPECT_FALSE(e.search_wall_guard) << m;
      EXPECT_EQ(e.search_expansions, 20) << m;
      EXPECT_NE(m.find("no path found within the expansion budget (20 footholds expanded"), std::string::npos) << m;
    }
  }
  {
    RoutePlannerOptions o;
    o.search_wall_guard_s = 0.0;  // the guard trips at its first look at the clock (64 expansions)
    const RoutePlanner planner(smallLimits(), o);
    try {
      planner.planFootsteps(route, feetAt(0, 0, 0, planner.resolveLimits({}).foot_separation_m), t, smallTiming(),
                            terrainCog());
      FAIL() << "planned past a zero wall-clock guard";
    } catch (const RouteError& e) {
      const std::string m = e.what();
      EXPECT_TRUE(e.search_wall_guard) << m;
      EXPECT_FALSE(e.search_budget_spent) << m;
      EXPECT_EQ(e.search_expansions, 64) << m;
      EXPECT_NE(m.find("stopped by its wall-clock safety guard"), std::string::npos) << m;
    }
  }
}

// ---- walked in Bullet ------------------------------------------------------------------------
// The searched plans walk straight steps along the feet's heading, turn on the spot and step long
// only past an edge (the shape costs of docs/FOOTSTEP_PLAN.md): block_45 and mat_30 over,
// block_30 onto, mat_90 over and the dog-leg walk; of the 32 angle cases at scene yaw 0, 21 walk
// (EveryAngle below, 17 besides the representative four) and 11 do not yet
// (DISABLED_EveryAngleNotYet; a failure prints the footsteps).

std::string yamlOf(const terrain::Terrain& t) {
  std::ostringstream y;
  y.precision(6);
  y << "terrain:\n";
  for (const auto& o : t.objects()) {
    y << "  - {id: " << o.id << ", type: box, center: [" << o.center_xy_m.x() << ", " << o.center_xy_m.y() << ", "
      << 0.5 * (o.top_z_m + o.bottom_z_m) << "], size: [" << 2 * o.half_size_m.x() << ", " << 2 * o.half_size_m.y()
      << ", " << o.top_z_m - o.bottom_z_m << "], yaw: " << o.yaw_rad << "}\n";
  }
  return y.str();
}

void expectWalks(const std::string& name, const terrain::Terrain& t, const Eigen::Vector2d& start, double start_yaw,
                 const std::vector<Waypoint>& waypoints) {
  std::ostringstream y;
  y.precision(6);
  y << "robot: small\n" << yamlOf(t) << "start: {x: " << start.x() << ", y: " << start.y() << ", yaw: " << start_yaw
    << "}\nroute:\n  waypoints:\n";
  for (const Waypoint& w : waypoints) y << "    - {x: " << w.x_m << ", y: " << w.y_m << ", yaw: " << w.yaw_rad << "}\n";
  y << "  edge_margin_m: 0.01\n"
       "timing: {step_time_s: 0.6, dsp_time_s: 0.15, swing_height_m: 0.02}\n"
       "cog_height: {mode: terrain, height_m: 0.18, smoothing_s: 0.4}\n"
       "expect: {goal_tolerance_m: 0.05, no_fall: true, max_mean_zmp_error_m: 0.02}\n"
       "controller: {angular_momentum_task: false}\n";
  SCOPED_TRACE(name + "\n" + y.str());
  const Scenario s = parseScenario(y.str(), name + ".yaml");
  std::unique_ptr<ScenarioRun> run_ptr;
  try {
    run_ptr = std::make_unique<ScenarioRun>(s);
  } catch (const std::exception& e) {
    ADD_FAILURE() << e.what();
    return;
  }
  ScenarioRun& run = *run_ptr;
  run.runToEnd();
  const Verdict v = run.verdict();
  std::string steps;
  for (const auto& st : run.plan().steps)
    steps += std::string(st.side == Side::Left ? "L" : "R") + "(" + std::to_string(st.placement.x_m) + ", " +
             std::to_string(st.placement.y_m) + ", " + std::to_string(st.placement.z_m) + ", " +
             std::to_string(st.placement.yaw_rad) + ")\n";
  EXPECT_TRUE(v.passed) << v.summary() << "\nthe footsteps:\n" << steps;
}

TEST(FootstepSearchBullet, RepresentativeAnglesWalk) {
  const std::vector<Scene> sc = scenes();
  struct Case {
    int scene;
    double deg;
    bool over;
  };
  for (const Case c : {Case{0, 45.0, true}, Case{1, 30.0, true}, Case{0, 30.0, false}, Case{1, 90.0, true}}) {
    const Trip tr = trip(sc[static_cast<std::size_t>(c.scene)], 0.0, c.deg, c.over);
    expectWalks(sc[static_cast<std::size_t>(c.scene)].name + "_" + std::to_string(int(c.deg)),
                sceneTerrain(sc[static_cast<std::size_t>(c.scene)], 0.0), tr.start, tr.start_yaw,
                {{tr.goal.x(), tr.goal.y(), tr.goal_yaw}});
  }
}

// Not passing yet: platform_90 onto (a 4 cm platform approached walking along its edge) is
// planned as side steps, a turn to face the platform and a step up onto it; the whole-body IK
// misses the swing foot by 10.6-11.9 mm for 41 cycles at the step up (step 11 of 28, the heel
// 35 mm from the edge behind it) and the controller stops (s10; with the lateral weight at 1 the
// 33-step plan completed with a mean ZMP error of 37.6 mm, over the 20 mm bound; on s9 it fell).
// It is EveryAngle's platform_90_onto below.
TEST(FootstepSearchBullet, DISABLED_PlatformAlongItsEdgeWalks) {
  const std::vector<Scene> sc = scenes();
  const Trip tr = trip(sc[3], 0.0, 90.0, false);
  expectWalks("platform_90", sceneTerrain(sc[3], 0.0), tr.start, tr.start_yaw, {{tr.goal.x(), tr.goal.y(), tr.goal_yaw}});
}

// The 32 angle cases at scene yaw 0 (scene, approach, onto or over), one test each so that ctest
// spreads them over the cores: EveryAngle/... walk (RepresentativeAnglesWalk's four are not
// repeated); DISABLED_EveryAngleNotYet/... do not walk yet (run them with
// --gtest_also_run_disabled_tests; docs/FOOTSTEP_PLAN.md has the table and why each fails).
struct AngleCase {
  int scene;
  int deg;
  bool over;
};

std::string angleCaseName(const AngleCase& c) {
  return scenes()[static_cast<std::size_t>(c.scene)].name + "_" + std::to_string(c.deg) + (c.over ? "_over" : "_onto");
}

void PrintTo(const AngleCase& c, std::ostream* os) { *os << angleCaseName(c); }

class FootstepSearchAngle : public ::testing::TestWithParam<AngleCase> {};

TEST_P(FootstepSearchAngle, Walks) {
  const AngleCase c = GetParam();
  const std::vector<Scene> sc = scenes();
  const Scene& scene = sc[static_cast<std::size_t>(c.scene)];
  const Trip tr = trip(scene, 0.0, c.deg, c.over);
  expectWalks(angleCaseName(c), sceneTerrain(scene, 0.0), tr.start, tr.start_yaw, {{tr.goal.x(), tr.goal.y(), tr.goal_yaw}});
}

// Scenes: 0 block (2 cm), 1 mat (1 cm), 2 stairs (3 x 3 cm), 3 platform (4 cm).
INSTANTIATE_TEST_SUITE_P(EveryAngle, FootstepSearchAngle,
                         ::testing::Values(AngleCase{0, 0, false}, AngleCase{0, 0, true}, AngleCase{0, 30, true},
                                           AngleCase{0, 45, false}, AngleCase{0, 90, true}, AngleCase{1, 0, false},
                                           AngleCase{1, 0, true}, AngleCase{1, 30, false}, AngleCase{1, 45, false},
                                           AngleCase{1, 45, true}, AngleCase{1, 90, false}, AngleCase{2, 30, true},
                                           AngleCase{2, 45, true}, AngleCase{2, 90, true}, AngleCase{3, 0, false},
                                           AngleCase{3, 45, true}, AngleCase{3, 90, true}),
                         [](const ::testing::TestParamInfo<AngleCase>& i) { return angleCaseName(i.param); });
INSTANTIATE_TEST_SUITE_P(DISABLED_EveryAngleNotYet, FootstepSearchAngle,
                         ::testing::Values(AngleCase{0, 90, false}, AngleCase{2, 0, false}, AngleCase{2, 0, true},
                                           AngleCase{2, 30, false}, AngleCase{2, 45, false}, AngleCase{2, 90, false},
                                           AngleCase{3, 0, true}, AngleCase{3, 30, false}, AngleCase{3, 30, true},
                                           AngleCase{3, 45, false}, AngleCase{3, 90, false}),
                         [](const ::testing::TestParamInfo<AngleCase>& i) { return angleCaseName(i.param); });

TEST(FootstepSearchBullet, DogLegBetweenBlocksWalks) {
  // Into the gap between a 1 cm and a 2 cm block, then out left past the 1 cm block's far corner
  // to a goal facing +y.
  terrain::Terrain t;
  t.add(terrain::TerrainObject::box("low_left", {0.30, 0.20, 0.005}, {0.30, 0.20, 0.01}));
  t.add(terrain::TerrainObject::box("low_right", {0.30, -0.20, 0.01}, {0.30, 0.20, 0.02}));
  expectWalks("dog_leg", t, {0.0, 0.0}, 0.0, {{0.30, 0.0, 0.0}, {0.60, 0.35, 1.5708}});
}

}  // namespace
}  // namespace walk::scenario
