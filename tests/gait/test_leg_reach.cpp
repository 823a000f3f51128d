// The legs' reach in the gait: the terrain-mode COG cap (cog_height.hpp) and the plan-level
// reach check of GaitGenerator (leg_reach.hpp).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gait_test_helpers.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/leg_reach.hpp"

namespace walk::gait {
namespace {

using test::adultLimits;
using test::expectPlanError;
using test::scenarioPath;
using test::smallLimits;

TEST(LegReach, HipsSitAtTheirZeroPostureOffsetFromTheCog) {
  const GaitLimits& L = smallLimits();
  // Zero posture (pelvis at the origin, soles at -leg length): hip-pitch axis a leg length above
  // its sole.
  const Eigen::Vector3d cog(0.0, 0.0, L.zero_posture_cog_height_m);
  const Eigen::Vector3d hip = hipPosition(L, Side::Left, cog, 0.0);
  EXPECT_NEAR(hip.z(), L.leg_length_m, 2e-3);
  EXPECT_NEAR(hip.y(), L.p_PelvisLeftSole_xy.y(), 5e-3);  // straight legs: the hip over its sole (COG on the midline)
  // The sole straight under the hip: the highest COG keeps the hip 0.93 L above it.
  const Eigen::Vector2d c_xy = cog.head<2>();
  const Eigen::Vector3d under(hip.x(), hip.y(), 0.0);
  const double h0 = maxCogHeightForReach(L, Side::Left, under, c_xy, 0.0);
  EXPECT_NEAR(h0 - L.zero_posture_cog_height_m, L.max_hip_to_sole_m - hip.z(), 1e-12);
  // 0.1 m behind: lower, and at that height the hip-to-sole distance is exactly the reach.
  const Eigen::Vector3d behind(hip.x() - 0.1, hip.y(), 0.0);
  const double h1 = maxCogHeightForReach(L, Side::Left, behind, c_xy, 0.0);
  EXPECT_LT(h1, h0);
  EXPECT_NEAR(hipToSoleDistance(L, Side::Left, behind, Eigen::Vector3d(0, 0, h1), 0.0), L.max_hip_to_sole_m, 1e-12);
  // Beyond the reach horizontally: no height works.
  EXPECT_TRUE(std::isinf(maxCogHeightForReach(L, Side::Left, Eigen::Vector3d(0.5, 0, 0), c_xy, 0.0)));
}

// Terrain mode on the stairs: every supporting leg within the cap (up to the blends between the
// capped targets) and the COG lowered below the nominal height where the trailing leg needs it.
TEST(LegReach, TerrainModeKeepsBothLegsWithinReachOnTheStairs) {
  for (const char* file : {"small_stairs.yaml", "adult_stairs.yaml"}) {
    SCOPED_TRACE(file);
    const FootstepPlan plan = loadFootstepPlan(scenarioPath(file));
    const GaitLimits& L = plan.robot == "small" ? smallLimits() : adultLimits();
    const GaitTrajectory g = GaitGenerator(L).generate(plan);
    double worst = 0.0, lowest_above_stance = INFINITY;
    for (const GaitSample& s : g.samples) {
      for (Side leg : {Side::Left, Side::Right}) {
        if (s.phase == SupportPhase::ssp && leg != s.stance) continue;
        worst = std::max(worst, hipToSoleDistance(L, leg, s.sole(leg).p, s.p_WCog, s.yaw_WPelvis_rad));
      }
      if (s.phase == SupportPhase::ssp) lowest_above_stance = std::min(lowest_above_stance, s.p_WCog.z() - s.sole(s.stance).p.z());
    }
    std::printf("%s: supporting legs' hip-to-sole at most %.4f m (%.3f x leg length), COG at least %.4f m above the "
                "stance sole in SSP (nominal %.3f m)\n",
                file, worst, worst / L.leg_length_m, lowest_above_stance, plan.cog_height.height_m);
    EXPECT_LE(worst, L.reject_hip_to_sole_m);
    EXPECT_LE(worst, 0.95 * L.leg_length_m);
    EXPECT_LT(lowest_above_stance, plan.cog_height.height_m - 0.005);  // the cap lowered it
    EXPECT_GE(lowest_above_stance, L.min_cog_height_m);
  }
}

// A near-straight constant COG height with long steps: the trailing leg would be over-extended
// in the DSP; rejected before the IK with the step, the time and the leg.
TEST(LegReach, GaitBeyondTheLegsReachIsRejectedWithTheStep) {
  const FootstepPlan plan = parseFootstepPlan(test::smallPlanHeader("{mode: constant, height_m: 0.20}") +
                                              test::straightSteps(4, 0.12));
  expectPlanError([&] { GaitGenerator(smallLimits()).generate(plan); }, 0,
                  "from its sole, beyond the leg's reach of 0.1988 m (0.97 x leg length 0.2050 m)");
}

}  // namespace
}  // namespace walk::gait
