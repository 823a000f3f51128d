// A robot is data (issue 15): variants of the small robot built in the test from its shipped URDF
// walk the flat 10-step scenario in Bullet, closed loop, the same as the original (final feet
// middle within 5 mm of the original's): one with the right leg's pitch axes mirrored to -y, one
// with every joint renamed (legs found from the tree), one with two continuous (unbounded) joints, one
// with URDF primitives (<box> feet, <cylinder> legs, <sphere> head) instead of collision meshes. Each variant has the small robot's profile
// beside it (a robot is its URDF plus its profile).
#include <gtest/gtest.h>

#include <filesystem>

#include <unistd.h>

#include "robot_variants.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/scenario/scenario_run.hpp"

using namespace walk;
using namespace walk::scenario;
namespace fs = std::filesystem;

namespace {

RunOutcome walkFlat10(const std::string& robot) {
  Scenario s = loadScenario(scenarioDir() + "/small_flat_10.yaml");
  s.robot = robot;
  RunOptions o;
  o.log = false;
  ScenarioRun run(s, o);
  run.runToEnd();
  const Verdict v = run.verdict();
  EXPECT_TRUE(v.passed) << robot << ": " << v.summary();
  return run.outcome();
}

const RunOutcome& original() {
  static const RunOutcome o = walkFlat10("small");
  return o;
}

class Variant : public ::testing::TestWithParam<const char*> {};

TEST_P(Variant, WalksFlat10LikeTheOriginal) {
  const fs::path dir = fs::temp_directory_path() / ("walk_variant_" + std::string(GetParam()) + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  const std::string v = GetParam();
  const std::string urdf = v == "mirrored"     ? test::mirroredSmallUrdf()
                           : v == "renamed"    ? test::renamedSmallUrdf()
                           : v == "continuous" ? test::continuousSmallUrdf()
                                               : test::primitivesSmallUrdf();
  const std::string path = test::writeRobot(dir, std::string("small_") + GetParam(), urdf);
  const RunOutcome o = walkFlat10(path);
  const RunOutcome& ref = original();
  fs::remove_all(dir);
  ASSERT_FALSE(o.fell) << o.fall_description;
  ASSERT_TRUE(o.completed) << o.controller_error;
  const double d = (o.final_feet_middle - ref.final_feet_middle).norm();
  std::printf("%s: final feet middle (%.4f, %.4f) m, original (%.4f, %.4f) m, %.2f mm apart\n", GetParam(),
              o.final_feet_middle.x(), o.final_feet_middle.y(), ref.final_feet_middle.x(), ref.final_feet_middle.y(), 1e3 * d);
  EXPECT_LT(d, 0.005);
  const Eigen::Vector2d goal(o.goal.x_m, o.goal.y_m);
  EXPECT_LT(std::abs((o.final_feet_middle - goal).norm() - (ref.final_feet_middle - goal).norm()), 0.005);
}

INSTANTIATE_TEST_SUITE_P(SmallRobot, Variant, ::testing::Values("mirrored", "renamed", "continuous", "primitives"));

}  // namespace
