// Issue 16: the small robot walks terrain a user brings, from a route with the default options
// (the robot profile's request timing and COG height, the terrain COG-height mode, no controller
// keys: the controller and gait choose by themselves), closed loop in Bullet. A grid of steps up
// and down (height, edge position along the walk), platforms, stairs, ramps up and down, a block
// under one foot and a plank. Each case must reach its goal within 5 cm without a fall, with the
// mean ZMP error within the shipped 20 mm. Cases measured to fail are kept, disabled, with what
// they did (run them with --gtest_also_run_disabled_tests); docs/SCENARIOS.md "Terrain grid".
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "walk/model/urdf_loader.hpp"
#include "walk/scenario/scenario_run.hpp"

namespace walk::scenario {
namespace {

struct GridCase {
  std::string name;
  std::string terrain;  // YAML list items, one per line
  double goal_x_m;
};

std::string box(const std::string& id, double x0, double x1, double h, double y = 0.0, double w = 0.5) {
  char buf[200];
  std::snprintf(buf, sizeof buf, "  - {id: %s, type: box, center: [%.4f, %.4f, %.4f], size: [%.4f, %.4f, %.4f]}\n", id.c_str(),
                0.5 * (x0 + x1), y, 0.5 * h, x1 - x0, w, h);
  return buf;
}

std::string slope(const std::string& id, double x0, double length, double h0, double angle_deg) {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "  - {id: %s, type: slope, center: [%.4f, 0.0], length: %.4f, width: 0.5, height_start: %.5f, angle_deg: %.1f}\n",
                id.c_str(), x0 + 0.5 * length, length, h0, angle_deg);
  return buf;
}

// A single ledge up (from the ground onto it) or down (starting on it), its edge at x = e.
GridCase stepUp(double h, double e) { return {"up_" + std::to_string(int(std::lround(h * 1000))) + "mm_edge_" + std::to_string(int(std::lround(e * 1000))) + "mm", box("ledge", e, 1.5, h), 0.8}; }
GridCase stepDown(double h, double e) { return {"down_" + std::to_string(int(std::lround(h * 1000))) + "mm_edge_" + std::to_string(int(std::lround(e * 1000))) + "mm", box("ledge", -0.5, e, h), 0.6}; }
// Up onto a 0.25 m platform and down off it.
GridCase platform(double h, double e) { return {"platform_" + std::to_string(int(std::lround(h * 1000))) + "mm_edge_" + std::to_string(int(std::lround(e * 1000))) + "mm", box("platform", e, e + 0.25, h), 0.8}; }
// Three stairs up and three down, 0.12 m treads.
GridCase stairs(double h) {
  std::string t;
  const double heights[5] = {h, 2 * h, 3 * h, 2 * h, h};
  for (int k = 0; k < 5; ++k) t += box("stair" + std::to_string(k), 0.2 + 0.12 * k, 0.2 + 0.12 * (k + 1), heights[k]);
  return {"stairs_" + std::to_string(int(std::lround(h * 1000))) + "mm", t, 1.05};
}
// Up a ramp onto a 0.2 m landing and down a ramp.
GridCase rampUpDown(double deg) {
  const double L = 0.25, top = L * std::tan(deg * 3.14159265358979 / 180.0);
  return {"ramp_up_down_" + std::to_string(int(deg)) + "deg",
          slope("up", 0.25, L, 0.0, deg) + box("landing", 0.25 + L, 0.45 + L, top) + slope("down", 0.45 + L, L, top, -deg), 1.2};
}
// Starting on a platform, down a ramp.
GridCase rampDown(double deg) {
  const double L = 0.25, top = L * std::tan(deg * 3.14159265358979 / 180.0);
  return {"ramp_down_" + std::to_string(int(deg)) + "deg", box("top", -0.5, 0.15, top) + slope("down", 0.15, L, top, -deg), 0.7};
}
// A 0.2 m long block under the left foot only (its inner edge 6 mm from the right foot's side).
GridCase blockUnderOneFoot(double h) { return {"block_left_foot_" + std::to_string(int(std::lround(h * 1000))) + "mm", box("block", 0.2, 0.4, h, 0.067, 0.126), 0.6}; }
// A plank 3 cm high and 0.15 m long across the path: up and down again.
GridCase plank() { return {"plank_30mm", box("plank", 0.2, 0.35, 0.03), 0.6}; }

// The small robot's profile request defaults (meshes/small/small.profile.yaml), as the server
// takes them for a route request.
std::string scenarioYaml(const GridCase& c) {
  static const RobotRequestDefaults d = loadRobot("small").profile.request;
  char head[600];
  std::snprintf(head, sizeof head,
                "robot: small\n"
                "route: {waypoints: [{x: %.3f, y: 0.0, yaw: 0.0}]}\n"
                "timing: {step_time_s: %.4f, dsp_time_s: %.4f, swing_height_m: %.4f}\n"
                "cog_height: {mode: terrain, height_m: %.4f}\n"
                "expect: {goal_tolerance_m: 0.05, no_fall: true, max_mean_zmp_error_m: 0.02}\n"
                "terrain:\n",
                c.goal_x_m, d.step_time_s, d.dsp_time_s, d.swing_height_m, d.cog_height_m);
  return head + c.terrain;
}

class SmallTerrainGrid : public ::testing::TestWithParam<GridCase> {};

TEST_P(SmallTerrainGrid, WalksFromARouteWithDefaultOptions) {
  const GridCase& c = GetParam();
  const Scenario s = parseScenario(scenarioYaml(c), c.name + ".yaml");
  ScenarioRun run(s);
  run.runToEnd();
  const Verdict v = run.verdict();
  EXPECT_TRUE(v.passed) << c.name << ": " << v.summary();
}

std::string caseName(const ::testing::TestParamInfo<GridCase>& info) { return info.param.name; }

// Measured to pass (docs/SCENARIOS.md "Terrain grid").
INSTANTIATE_TEST_SUITE_P(Walks, SmallTerrainGrid,
                         ::testing::Values(stepUp(0.02, 0.26), stepUp(0.03, 0.20), stepUp(0.03, 0.26), stepUp(0.04, 0.23),
                                           stepDown(0.02, 0.23), stepDown(0.03, 0.20), stepDown(0.03, 0.23),
                                           stepDown(0.03, 0.26), platform(0.02, 0.20), platform(0.03, 0.20),
                                           platform(0.03, 0.24), rampUpDown(12), rampDown(12), blockUnderOneFoot(0.02),
                                           plank(),
                                           // Out of NotYet on 2026-12-22 (s8-small: they pass on main f77ce61).
                                           stepUp(0.04, 0.20), platform(0.02, 0.24), rampDown(6),
                                           // The trailing foot meets the landed one after a step down
                                           // (RoutePlannerOptions::meet_after_step_down_fraction).
                                           stairs(0.03),
                                           // The toe over the edge of a high drop (GaitLimits::max_toe_overhang_m):
                                           // the step over the edge 0.10 m instead of 0.12 m (s9-small).
                                           stepDown(0.04, 0.20), stepDown(0.04, 0.23), platform(0.04, 0.20),
                                           // The landing drift correction keeps a slip beyond one swing's 1 cm
                                           // correction and brings the feet back over the next swings
                                           // (ControllerOptions::max_sole_drift_foot_lengths, s10-small).
                                           stepDown(0.04, 0.26), blockUnderOneFoot(0.03)),
                         caseName);

// Measured to fail (docs/SCENARIOS.md "Terrain grid"): not yet in the envelope; kept so that they
// are run when the controller changes.
INSTANTIATE_TEST_SUITE_P(DISABLED_NotYet, SmallTerrainGrid,
                         ::testing::Values(stepUp(0.04, 0.26), platform(0.04, 0.24), stairs(0.035), stairs(0.04)),
                         caseName);

}  // namespace
}  // namespace walk::scenario
