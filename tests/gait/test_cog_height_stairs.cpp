// COG height on stairs down (CogHeightOptions::step_down_over_higher_foot, landing_descent_in_ssp,
// reach_cap_fraction): the trailing step's SSP over the higher foot, the landing-capped descent
// within the leading step's SSP; off by default (the gait unchanged).
#include <gtest/gtest.h>

#include "gait_test_helpers.hpp"
#include "walk/gait/gait_generator.hpp"

using namespace walk;
using namespace walk::gait;
using namespace walk::gait::test;

namespace {

// c_z at fraction u of the SSP of plan step `step`.
double czInSsp(const GaitTrajectory& g, int step, double u) {
  for (const SupportInterval& iv : g.schedule.intervals()) {
    if (iv.step == step && iv.phase == SupportPhase::ssp) {
      const auto k = static_cast<std::size_t>(std::lround((iv.t0_s + u * iv.duration()) / g.dt_s));
      return g.samples[std::min(k, g.samples.size() - 1)].p_WCog.z();
    }
  }
  ADD_FAILURE() << "no SSP for step " << step;
  return 0.0;
}

GaitTrajectory stairs(const CogHeightOptions& c) {
  GaitOptions o;
  o.heel_lift.enabled = true;
  o.cog_height = c;
  return GaitGenerator(smallLimits(), o).generate(loadFootstepPlan(scenarioPath("small_stairs.yaml")));
}

TEST(CogHeightStairs, OffByDefault) {
  const CogHeightOptions d;
  EXPECT_FALSE(d.step_down_over_higher_foot);
  EXPECT_FALSE(d.landing_descent_in_ssp);
  EXPECT_LE(d.reach_cap_fraction, 0.0);
}

// small_stairs.yaml: steps 6, 8, 10 lead down (stance on the upper tread), 7, 9, 11 trail down
// (stance on the lower tread, the swing foot lifting from the upper one).
TEST(CogHeightStairs, TrailingStepDownKeepsTheCogOverTheHigherFoot) {
  CogHeightOptions on;
  on.step_down_over_higher_foot = true;
  const GaitTrajectory a = stairs({}), b = stairs(on);
  for (int step : {7, 9}) {
    // Higher at the trailing lift-off; never above the straight-leg height over the stance sole.
    EXPECT_GT(czInSsp(b, step, 0.0), czInSsp(a, step, 0.0) + 0.005) << step;
    const double ground = b.footholds[static_cast<std::size_t>(step + 1)][0].p.z();  // the lower tread
    EXPECT_LE(czInSsp(b, step, 0.5) - ground, smallLimits().max_cog_height_m) << step;
  }
  // The way up is not a step down: unchanged but for the reach cap's first LQSI pass (its
  // horizontal COG previews the changed heights ahead: < 1 um here).
  for (int step : {0, 1, 2, 3, 4, 5}) EXPECT_NEAR(czInSsp(b, step, 0.5), czInSsp(a, step, 0.5), 1e-6) << step;
}

TEST(CogHeightStairs, LandingCappedDescentHappensWithinTheLeadingSsp) {
  CogHeightOptions on;
  on.step_down_over_higher_foot = true;
  const GaitTrajectory a = stairs(on);
  on.landing_descent_in_ssp = true;
  const GaitTrajectory b = stairs(on);
  for (int step : {6, 8, 10}) {
    // Without: the SSP at the landing-capped height from its start. With: it starts higher (the
    // lift-off legs' target) and descends to the same height by touch-down.
    EXPECT_NEAR(czInSsp(a, step, 0.0), czInSsp(a, step, 1.0), 1e-6) << step;
    EXPECT_GT(czInSsp(b, step, 0.0), czInSsp(b, step, 1.0) + 0.01) << step;
    EXPECT_NEAR(czInSsp(b, step, 1.0), czInSsp(a, step, 1.0), 1e-6) << step;
  }
}

TEST(CogHeightStairs, ReachCapFractionRaisesTheCappedTargets) {
  CogHeightOptions lo, hi;
  lo.reach_cap_fraction = 0.93;
  hi.reach_cap_fraction = 0.96;
  const GaitTrajectory a = stairs(lo), b = stairs(hi), d = stairs({});
  EXPECT_GT(czInSsp(b, 6, 0.5), czInSsp(a, 6, 0.5) + 0.002);    // the landing leg caps step 6
  EXPECT_NEAR(czInSsp(a, 6, 0.5), czInSsp(d, 6, 0.5), 1e-9);     // 0.93: the limits' default
}

}  // namespace
