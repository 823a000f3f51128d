// Footstep plan parsing, the limits derived from the robots, and every rejection case.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "gait_test_helpers.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/plan_validation.hpp"

using namespace walk;
using namespace walk::gait;
using namespace walk::gait::test;

TEST(GaitLimits, SmallRobotGeometryAtTheZeroPosture) {
  const GaitLimits& L = smallLimits();
  EXPECT_EQ(L.robot, "small");
  EXPECT_NEAR(L.leg_length_m, 0.205, 1e-9);  // hip pitch axes 0.205 m above the soles (ROBOTS.md)
  EXPECT_NEAR(L.hip_width_m, 0.08, 1e-9);
  EXPECT_NEAR(L.footLength(), 0.10, 1e-6);   // foot 0.100 x 0.060 m, ankle 0.040 m from the heel
  EXPECT_NEAR(L.footWidth(), 0.06, 1e-6);
  EXPECT_NEAR(L.foot_min_S.x(), -0.04, 1e-6);
  EXPECT_NEAR(L.zero_posture_cog_height_m, 0.2126, 1e-3);
  EXPECT_NEAR(L.top_above_cog_m, 0.43 - 0.2126, 1e-3);
  EXPECT_GT(L.max_step_reach_m, L.hip_width_m);
  EXPECT_LT(L.max_step_reach_m, 2.0 * L.leg_length_m);
  // The collision geometry's farthest point across (the arms at the zero posture), beyond the hips.
  EXPECT_NEAR(L.body_half_width_m, 0.0875, 1e-3);
  EXPECT_GT(L.body_half_width_m, 0.5 * L.hip_width_m + 0.5 * L.footWidth());
}

TEST(GaitLimits, AdultRobotGeometryAtTheZeroPosture) {
  const GaitLimits& L = adultLimits();
  EXPECT_NEAR(L.leg_length_m, 0.72, 1e-9);
  EXPECT_NEAR(L.hip_width_m, 0.18, 1e-9);
  EXPECT_NEAR(L.footLength(), 0.24, 1e-6);
  EXPECT_NEAR(L.footWidth(), 0.12, 1e-6);
  EXPECT_GT(L.max_step_up_m, 0.15);  // 15 cm stairs are within reach
  EXPECT_NEAR(L.body_half_width_m, 0.26, 1e-3);  // the arms' collision geometry at the zero posture
}

TEST(FootstepPlan, ParsesAllFieldsWithDefaultsAndOverrides) {
  const FootstepPlan p = parseFootstepPlan(R"(
robot: small
description: a test
defaults: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.02, final_dsp_s: 1.5}
cog_height: {mode: terrain, height_m: 0.19, smoothing_s: 0.3}
steps:
  - {side: right, x: 0.05, y: -0.04, z: 0.0, yaw: 0.0}
  - {side: left, x: 0.10, y: 0.04, z: 0.0, yaw: 0.1, step_time_s: 0.7, dsp_time_s: 0.2, swing_height_m: 0.03, cog_height_m: 0.18}
terrain:
  - {id: b, type: box, center: [1.0, 0.0, 0.01], size: [0.2, 0.2, 0.02]}
)");
  EXPECT_EQ(p.robot, "small");
  EXPECT_DOUBLE_EQ(p.defaults.initial_dsp_s, 1.0);
  EXPECT_DOUBLE_EQ(p.defaults.final_dsp_s, 1.5);
  EXPECT_EQ(p.cog_height.mode, CogHeightMode::terrain);
  EXPECT_DOUBLE_EQ(p.cog_height.smoothing_s, 0.3);
  EXPECT_FALSE(p.initial_left.has_value());
  ASSERT_EQ(p.steps.size(), 2u);
  EXPECT_EQ(p.steps[0].side, Side::Right);
  EXPECT_DOUBLE_EQ(p.timing(0).step_time_s, 0.5);
  EXPECT_DOUBLE_EQ(p.timing(1).step_time_s, 0.7);
  EXPECT_DOUBLE_EQ(p.timing(1).dsp_time_s, 0.2);
  EXPECT_DOUBLE_EQ(p.timing(1).swing_height_m, 0.03);
  EXPECT_DOUBLE_EQ(*p.steps[1].cog_height_m, 0.18);
  EXPECT_DOUBLE_EQ(p.steps[1].placement.yaw_rad, 0.1);
  EXPECT_EQ(p.terrain.objects().size(), 1u);
  // Default initial feet: the zero-posture soles on the ground.
  const auto feet = initialFeet(p, smallLimits());
  EXPECT_NEAR(feet[0].y_m, 0.04, 1e-9);
  EXPECT_NEAR(feet[1].y_m, -0.04, 1e-9);
}

TEST(FootstepPlan, ProfileModeAndTerrainFile) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / "walk_gait_test";
  std::filesystem::create_directories(dir);
  {
    std::FILE* f = std::fopen((dir / "t.yaml").c_str(), "w");
    std::fputs("terrain:\n  - {id: blk, type: box, center: [1, 0, 0.01], size: [0.2, 0.2, 0.02]}\n", f);
    std::fclose(f);
    f = std::fopen((dir / "p.yaml").c_str(), "w");
    std::fputs((smallPlanHeader("{mode: profile, points: [[0, 0.19], [2.0, 0.18], [3.0, 0.19]]}") +
                "terrain_file: t.yaml\n" + straightSteps(2, 0.05)).c_str(), f);
    std::fclose(f);
  }
  const FootstepPlan p = loadFootstepPlan((dir / "p.yaml").string());
  ASSERT_EQ(p.cog_height.profile.size(), 3u);
  EXPECT_DOUBLE_EQ(p.cog_height.profile[1].first, 2.0);
  ASSERT_NE(p.terrain.find("blk"), nullptr);
  expectPlanError([&] { loadFootstepPlan((dir / "missing.yaml").string()); }, -1, "cannot open the footstep plan");
}

TEST(FootstepPlan, EveryScenarioPlanParsesAndValidates) {
  for (const char* name : {"small_flat_10.yaml", "small_stairs.yaml", "small_slope_10deg.yaml", "small_turn_90.yaml",
                           "adult_flat_10.yaml", "adult_stairs.yaml", "adult_overhead_block.yaml"}) {
    SCOPED_TRACE(name);
    const FootstepPlan p = loadFootstepPlan(scenarioPath(name));
    const GaitLimits& L = p.robot == "small" ? smallLimits() : adultLimits();
    EXPECT_NO_THROW(validatePlan(p, L));
  }
}

TEST(FootstepPlanRejects, NaNNamesStepAndField) {
  std::string s = smallPlanHeader() + straightSteps(3, 0.05) + "  - {side: left, x: 0.2, y: 0.04, z: 0, yaw: .nan}\n";
  expectPlanError([&] { parseFootstepPlan(s); }, 3, "step 3: field 'yaw' is NaN");
}

TEST(FootstepPlanRejects, MissingFieldNamesIt) {
  std::string s = smallPlanHeader() + "steps:\n  - {x: 0.05, y: -0.04, z: 0, yaw: 0}\n";
  expectPlanError([&] { parseFootstepPlan(s); }, 0, "step 0: missing field 'side'");
  s = smallPlanHeader() + "steps:\n  - {side: right, x: 0.05, z: 0, yaw: 0}\n";
  expectPlanError([&] { parseFootstepPlan(s); }, 0, "step 0: missing field 'y'");
  expectPlanError([&] { parseFootstepPlan("robot: small\ncog_height: {mode: constant, height_m: 0.19}\n" + straightSteps(1, 0.05)); },
                  -1, "plan: missing field 'defaults'");
  expectPlanError([&] { parseFootstepPlan("robot: small\ndefaults: {step_time_s: 0.5, dsp_time_s: 0.1}\n"
                                          "cog_height: {mode: constant, height_m: 0.19}\n" + straightSteps(1, 0.05)); },
                  -1, "defaults: missing field 'swing_height_m'");
}

TEST(FootstepPlanRejects, MalformedFields) {
  const std::string h = smallPlanHeader();
  expectPlanError([&] { parseFootstepPlan(h + "steps:\n  - {side: middle, x: 0, y: 0, z: 0, yaw: 0}\n"); }, 0,
                  "step 0: field 'side' is 'middle'");
  expectPlanError([&] { parseFootstepPlan(h + "steps:\n  - {side: left, x: 0, y: 0, z: 0, yw: 0}\n"); }, 0,
                  "step 0: unknown field 'yw'");
  expectPlanError([&] { parseFootstepPlan(h + straightSteps(1, 0.05) + "  - {side: left, x: 0.1, y: 0.04, z: 0, yaw: 0, dsp_time_s: 0.6}\n"); },
                  1, "step 1: dsp_time_s 0.6 s must be shorter than step_time_s 0.5 s");
  expectPlanError([&] { parseFootstepPlan(h + straightSteps(1, 0.05) + "  - {side: left, x: 0.1, y: 0.04, z: 0, yaw: 0, step_time_s: -1}\n"); },
                  1, "step 1: field 'step_time_s' = -1 must be > 0");
  expectPlanError([&] { parseFootstepPlan(h + "steps:\n  - {side: left, x: 0.1, y: 0.04, z: 0, yaw: 0, cog_height_m: 0.2}\n"); },
                  0, "step 0: field 'cog_height_m' needs cog_height mode 'terrain'");
  expectPlanError([&] { parseFootstepPlan(smallPlanHeader("{mode: wobbly}") + straightSteps(1, 0.05)); }, -1,
                  "cog_height: unknown mode 'wobbly'");
  expectPlanError([&] { parseFootstepPlan(smallPlanHeader("{mode: profile, points: [[0, 0.19], [0, 0.18]]}") + straightSteps(1, 0.05)); },
                  -1, "cog_height point 1: t_s = 0 must be after the previous point");
  expectPlanError([&] { parseFootstepPlan(h + "steps: []\n"); }, -1, "'steps' must be a non-empty list");
  expectPlanError([&] { parseFootstepPlan(h + straightSteps(1, 0.05) + "terrain:\n  - {id: q, type: box}\n"); }, -1,
                  "terrain object 0 ('q'): missing field 'center'");
  expectPlanError([&] { parseFootstepPlan("robot: [unclosed\n"); }, -1, "YAML syntax error");
}

namespace {
void expectInvalid(const std::string& yaml, int step, const std::string& needle) {
  const FootstepPlan p = parseFootstepPlan(yaml);
  expectPlanError([&] { validatePlan(p, smallLimits()); }, step, needle);
}
}  // namespace

TEST(FootstepPlanRejects, StepBeyondTheLegsReach) {
  expectInvalid(smallPlanHeader() + straightSteps(5, 0.05) + "  - {side: right, x: 0.61, y: -0.04, z: 0, yaw: 0}\n", 5,
                "step 5: 0.42 m from the stance foot, beyond the leg's reach of 0.20 m");
}

TEST(FootstepPlanRejects, StepHeightBeyondTheRobot) {
  const std::string terrain = "terrain:\n  - {id: tall, type: box, center: [0.20, -0.04, 0.04], size: [0.12, 0.08, 0.08]}\n";
  expectInvalid(smallPlanHeader() + straightSteps(2, 0.05) + "  - {side: right, x: 0.20, y: -0.04, z: 0.08, yaw: 0}\n" + terrain, 2,
                "step 2: 0.080 m above the stance foot, beyond the robot's step height limit of 0.061 m");
  expectInvalid(smallPlanHeader() + straightSteps(1, 0.05) + "  - {side: left, x: 0.1, y: 0.04, z: 0, yaw: 0, swing_height_m: 0.2}\n",
                1, "step 1: swing height 0.200 m is beyond the robot's limit of 0.082 m");
}

TEST(FootstepPlanRejects, OverlappingFeet) {
  expectInvalid(smallPlanHeader() + straightSteps(2, 0.05) + "  - {side: right, x: 0.12, y: 0.0, z: 0, yaw: 0}\n", 2,
                "step 2: overlaps the other foot");
  // Clear of the other foot but on its far side: the legs would cross.
  expectInvalid(smallPlanHeader() + straightSteps(2, 0.05) + "  - {side: right, x: 0.12, y: 0.11, z: 0, yaw: 0}\n", 2,
                "step 2: the right foot is -0.070 m to the right of the left foot, less than the minimum lateral separation");
  expectInvalid("robot: small\ndefaults: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.02}\n"
                "cog_height: {mode: constant, height_m: 0.19}\n"
                "initial:\n  left: {x: 0, y: 0.02, z: 0, yaw: 0}\n  right: {x: 0, y: -0.02, z: 0, yaw: 0}\n" +
                    straightSteps(1, 0.05),
                -1, "initial feet: the left and right feet overlap");
}

TEST(FootstepPlanRejects, FootNotOnTheTerrain) {
  const std::string block = "terrain:\n  - {id: blk, type: box, center: [0.37, 0.0, 0.015], size: [0.2, 0.4, 0.03]}\n";
  // z says 0 but the block is there.
  expectInvalid(smallPlanHeader() + straightSteps(4, 0.05) + "  - {side: right, x: 0.30, y: -0.04, z: 0, yaw: 0}\n" + block, 4,
                "step 4: z = 0.000 m but the terrain under (0.300, -0.040) is at 0.030 m");
  // On the block but the heel hangs over its edge.
  expectInvalid(smallPlanHeader() + straightSteps(3, 0.05) + "  - {side: left, x: 0.29, y: 0.04, z: 0.03, yaw: 0}\n" + block, 3,
                "step 3: the foot's rear-right corner is 0.030 m above the terrain (the foot hangs over an edge)");
  // On the ground with the toe inside the block.
  expectInvalid(smallPlanHeader() + straightSteps(3, 0.05) + "  - {side: left, x: 0.23, y: 0.04, z: 0, yaw: 0}\n" + block, 3,
                "step 3: the foot's front-left corner is inside terrain object 'blk'");
}

TEST(FootstepPlanRejects, RobotMismatchYawAndCogHeight) {
  std::string s = smallPlanHeader() + straightSteps(2, 0.05);
  s.replace(s.find("small"), 5, "adult");
  expectInvalid(s, -1, "plan: robot 'adult' but the limits are those of robot 'small'");
  expectInvalid(smallPlanHeader() + straightSteps(1, 0.05) + "  - {side: left, x: 0.1, y: 0.04, z: 0, yaw: 1.2}\n", 1,
                "step 1: turned 1.20 rad from the stance foot, beyond the limit of 0.80 rad");
  expectInvalid(smallPlanHeader("{mode: constant, height_m: 0.3}") + straightSteps(2, 0.05), -1,
                "cog_height: height_m = 0.300 m is outside the robot's range [0.128, 0.213] m");
  expectInvalid(smallPlanHeader("{mode: terrain, height_m: 0.19}") + straightSteps(1, 0.05) +
                    "  - {side: left, x: 0.1, y: 0.04, z: 0, yaw: 0, cog_height_m: 0.05}\n",
                1, "step 1: cog_height_m = 0.050 m is outside the robot's range");
}

TEST(FootstepPlan, TheAnnotatedExampleInTheDocsIsAValidPlan) {
  std::FILE* f = std::fopen((std::string(WALK_SOURCE_DIR) + "/docs/FOOTSTEP_PLAN.md").c_str(), "r");
  ASSERT_NE(f, nullptr);
  std::string doc;
  char buf[4096];
  for (std::size_t n; (n = std::fread(buf, 1, sizeof buf, f)) > 0;) doc.append(buf, n);
  std::fclose(f);
  const std::size_t begin = doc.find("```yaml\n");
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = doc.find("```", begin + 8);
  const FootstepPlan p = parseFootstepPlan(doc.substr(begin + 8, end - begin - 8));
  EXPECT_EQ(p.steps.size(), 3u);
  EXPECT_EQ(p.cog_height.mode, CogHeightMode::terrain);
  EXPECT_NO_THROW(validatePlan(p, smallLimits()));
}
