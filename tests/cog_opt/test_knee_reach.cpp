// The leg-reach bound from the leg geometry (knee_reach.hpp): hip-to-sole of a bent leg by
// forward kinematics, and the gait factor for a knee margin.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "robots.hpp"
#include "walk/cog_opt/cz_pipeline.hpp"
#include "walk/cog_opt/knee_reach.hpp"

namespace walk::cog_opt {
namespace {

TEST(KneeReach, HipToSoleShrinksAsTheKneeBends) {
  for (const Model* m : {&test::adultRobot(), &test::smallRobot()}) {
    SCOPED_TRACE(m->name);
    const gait::GaitLimits L = gait::gaitLimitsFromModel(*m);
    // Straight knee: the zero posture, one leg length.
    EXPECT_NEAR(hipToSoleAtKnee(*m, Side::Left, 0.0), L.leg_length_m, 1e-12);
    double prev = L.leg_length_m;
    for (double knee = 0.1; knee < 1.5; knee += 0.1) {
      const double d = hipToSoleAtKnee(*m, Side::Left, knee);
      EXPECT_LT(d, prev) << knee;
      prev = d;
      // Thigh and shank of nearly equal length: about L cos(knee / 2) (law of cosines) over the
      // walking range; the ankle-to-sole offset does not shorten, so deeper bends deviate more.
      if (knee < 0.8) {
        EXPECT_NEAR(d / L.leg_length_m, std::cos(0.5 * knee), 0.02) << knee;
      }
    }
    EXPECT_NEAR(hipToSoleAtKnee(*m, Side::Right, 0.4), hipToSoleAtKnee(*m, Side::Left, 0.4), 1e-9);
  }
}

// The factor the optimiser checks and the Table 7-3 scenarios walk with (their gait_limits).
TEST(KneeReach, KneeMarginGivesTheGaitsRejectFraction) {
  const Model& m = test::adultRobot();
  const double margin = CzPipelineOptions{}.knee_margin_rad;
  const gait::GaitLimitFactors f = kneeMarginLimitFactors(m, margin);
  const gait::GaitLimits L = gait::gaitLimitsFromModel(m, f);
  EXPECT_NEAR(L.reject_hip_to_sole_m, hipToSoleAtKnee(m, Side::Left, margin), 1e-12);
  EXPECT_GT(f.reject_leg_extension_fraction, gait::GaitLimitFactors{}.reject_leg_extension_fraction);
  EXPECT_LT(f.reject_leg_extension_fraction, 1.0);
  // Other factors pass through.
  gait::GaitLimitFactors base;
  base.max_leg_extension_fraction = 0.9;
  EXPECT_DOUBLE_EQ(kneeMarginLimitFactors(m, margin, base).max_leg_extension_fraction, 0.9);
}

TEST(KneeReach, BadMarginsAndAnglesAreNamed) {
  const Model& m = test::adultRobot();
  try {
    kneeMarginLimitFactors(m, -0.1);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("knee margin -0.1"), std::string::npos) << e.what();
  }
  try {
    hipToSoleAtKnee(m, Side::Right, 3.0);
    ADD_FAILURE() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("knee angle 3.0"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("right knee"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace walk::cog_opt
