// Table 7-3's experiments 1 (constant c_z) and 2 (optimised c_z) on Table 5-1's walk, closed loop
// in Bullet (ScenarioRun: WalkingController, simulated motors), and the mean absolute knee
// torque of both knees as the motors measure it (Table 7-5). The shipped scenarios
// scenarios/adult_table_7_3_{constant,optimised}.yaml, same controller settings and gait limits
// (the reach check of the optimiser's knee margin); the optimised one resolves cog_height mode
// `optimised` from the database. Results: docs/COG_HEIGHT_OPT.md.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "robots.hpp"
#include "walk/cog_opt/cz_pipeline.hpp"
#include "walk/cog_opt/knee_reach.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/scenario/scenario_run.hpp"

namespace walk::cog_opt {
namespace {

scenario::KneeTorque walk(const std::string& name, double* mean_cz_m) {
  const scenario::Scenario s = scenario::loadScenario(std::string(WALK_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
  scenario::ScenarioRun run(s);
  run.runToEnd();
  const scenario::Verdict v = run.verdict();
  EXPECT_TRUE(v.passed) << name << ": " << v.summary();
  double sum = 0.0;
  for (const gait::GaitSample& g : run.gait().samples) sum += g.p_WCog.z();
  *mean_cz_m = sum / static_cast<double>(run.gait().samples.size());
  // What the stabiliser and the servos make of the planned height: Bullet's COG minus the plan.
  double dz = 0.0;
  for (const scenario::CycleLog& c : run.log()) dz += c.p_WCogBullet.z() - c.p_WCogPlanned.z();
  dz /= static_cast<double>(run.log().size());
  std::printf("%s: Bullet's COG is %.2f mm %s the planned c_z on average\n", name.c_str(), 1e3 * std::abs(dz), dz < 0 ? "below" : "above");
  const scenario::KneeTorque k = run.kneeTorque();
  // Every cycle of the gait is counted once (both knees).
  EXPECT_NEAR(k.samples, static_cast<int>(run.gait().samples.size()), 2) << name;
  // A supporting knee carries the body, a swinging one only its shank and foot.
  EXPECT_GT(k.mean_abs_support_Nm, 3.0 * k.mean_abs_swing_Nm) << name;
  std::printf("%s: mean c_z %.4f m; mean |knee torque| %.3f N m (steps %.3f, support %.3f, swing %.3f), %d cycles\n",
              name.c_str(), *mean_cz_m, k.mean_abs_Nm, k.mean_abs_steps_Nm, k.mean_abs_support_Nm, k.mean_abs_swing_Nm,
              k.samples);
  return k;
}

// Both experiments walk with the reach check of the optimiser's knee margin (their gait_limits),
// the bound the database was built with.
TEST(Table73, ScenariosUseTheOptimisersReachBound) {
  const double f =
      kneeMarginLimitFactors(test::adultRobot(), CzPipelineOptions{}.knee_margin_rad).reject_leg_extension_fraction;
  for (const char* name : {"adult_table_7_3_constant", "adult_table_7_3_optimised"}) {
    const scenario::Scenario s = scenario::loadScenario(std::string(WALK_SOURCE_DIR) + "/scenarios/" + name + ".yaml");
    EXPECT_TRUE(s.limit_factors_given) << name;
    EXPECT_NEAR(s.limit_factors.reject_leg_extension_fraction, f, 1e-6) << name;
  }
}

TEST(Table73, ConstantAndOptimisedHeightWalkAndTheirKneeTorquesAreMeasured) {
  double cz_constant = 0.0, cz_optimised = 0.0;
  const scenario::KneeTorque c = walk("adult_table_7_3_constant", &cz_constant);
  const scenario::KneeTorque o = walk("adult_table_7_3_optimised", &cz_optimised);
  const double drop = (c.mean_abs_Nm - o.mean_abs_Nm) / c.mean_abs_Nm;
  std::printf("mean |knee torque| drop from experiment 1 to 2: %.2f%% (dissertation, Table 7-5: 20.9%%); mean c_z %.4f -> %.4f m "
              "(%+.2f%%; Table 7-3: +1.97%%)\n",
              100.0 * drop, cz_constant, cz_optimised, 100.0 * (cz_optimised - cz_constant) / cz_constant);
  // The must-show: experiment 2 (optimised) against experiment 1 (the constant 0.733 m).
  // The optimised profile is higher on average and its knees straighter (docs/COG_HEIGHT_OPT.md,
  // "Table 7-3"; against the best constant 0.748 m there is no such drop).
  EXPECT_GT(cz_optimised, cz_constant + 0.01);
  EXPECT_GE(drop, 0.20);
  EXPECT_LT(o.mean_abs_support_Nm, c.mean_abs_support_Nm);
}

}  // namespace
}  // namespace walk::cog_opt
