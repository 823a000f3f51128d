// The height sweep of Fig. 4-25 (section 4.5.3) in Bullet, small robot, the pattern alone (no
// ZMP feedback, no stabiliser: the joint trajectories played back, as the dissertation's ADAMS
// runs): the constant-height preview pattern ignores c_z'' in its ZMP, so the true ZMP of its COG
// path leaves the reference by ~ c_z'' (c - p) / (g + c_z''); the LQSI's does not. At a max c_z
// acceleration where the preview pattern makes the robot fall, the LQSI walks
// (walk-sim height-sweep, docs/SCENARIOS.md).
#include <gtest/gtest.h>

#include <cmath>

#include "walk/scenario/scenario_run.hpp"

namespace walk::scenario {
namespace {

Scenario sweepScenario(double max_accel_mps2) {
  Scenario s = loadScenario(scenarioDir() + "/small_height_sweep.yaml");
  s.height_sweep->max_accel_mps2 = max_accel_mps2;
  s.controller.zmp_feedback = false;
  s.controller.stabiliser = false;
  return s;
}

struct OpenLoopWalk {
  RunOutcome outcome;
  double pattern_zmp_error_m = 0.0;  // mean |true point-mass ZMP of the commanded COG - model ZMP|
};

OpenLoopWalk walk(double max_accel_mps2, PatternGenerator pattern) {
  RunOptions ro;
  ro.pattern = pattern;
  ro.log = false;
  ScenarioRun run(sweepScenario(max_accel_mps2), ro);
  const double T = run.controller().options().control_period_s, g = 9.81;
  std::vector<control::CycleRecord> rec;
  std::vector<double> a_z;
  int last_k = 0;
  while (run.step()) {
    const int k = run.controller().cycle();
    if (k == last_k) continue;
    last_k = k;
    rec.push_back(run.controller().lastRecord());
    a_z.push_back(run.gait().samples[static_cast<std::size_t>(k)].a_WCog.z());
  }
  OpenLoopWalk w;
  w.outcome = run.outcome();
  double sum = 0.0;
  int n = 0;
  for (std::size_t k = 1; k + 1 < rec.size(); ++k) {
    const Eigen::Vector2d c = rec[k].p_WCogCommanded.head<2>();
    const Eigen::Vector2d c_dd =
        (rec[k + 1].p_WCogCommanded.head<2>() - 2.0 * c + rec[k - 1].p_WCogCommanded.head<2>()) / (T * T);
    const double h = rec[k].p_WCogCommanded.z() - rec[k].p_WZmpRef.z();
    const Eigen::Vector2d p_true = c - c_dd * h / (g + a_z[k]);  // (4-1..4-4), NOTES.md
    sum += (p_true - rec[k].p_WZmpModel.head<2>()).norm();
    ++n;
  }
  w.pattern_zmp_error_m = n > 0 ? sum / n : 0.0;
  return w;
}

TEST(HeightSweepBullet, PreviewPatternsZmpErrorGrowsWithTheCzAccelerationTheLqsisDoesNot) {
  const OpenLoopWalk lqsi = walk(6.0, PatternGenerator::lqsi), preview = walk(6.0, PatternGenerator::preview);
  ASSERT_TRUE(lqsi.outcome.completed && !lqsi.outcome.fell) << lqsi.outcome.fall_description;
  ASSERT_TRUE(preview.outcome.completed && !preview.outcome.fell) << preview.outcome.fall_description;
  std::printf("open loop, 6 m/s^2: pattern ZMP error LQSI %.2f mm, preview %.2f mm; measured ZMP error %.1f / %.1f mm\n",
              lqsi.pattern_zmp_error_m * 1e3, preview.pattern_zmp_error_m * 1e3, lqsi.outcome.zmp_error.mean_m() * 1e3,
              preview.outcome.zmp_error.mean_m() * 1e3);
  // Measured (walk-sim height-sweep, open): 0.82 vs 6.87 mm.
  EXPECT_LT(lqsi.pattern_zmp_error_m, 0.3 * preview.pattern_zmp_error_m);
  // Without height change the two patterns are alike (error from the sampling only).
  const OpenLoopWalk preview_low = walk(1.0, PatternGenerator::preview);
  EXPECT_GT(preview.pattern_zmp_error_m, 3.0 * preview_low.pattern_zmp_error_m);
}

TEST(HeightSweepBullet, OpenLoopTheLqsiWalksWhereThePreviewPatternFalls) {
  // Measured open-loop limits (walk-sim height-sweep --feedback open): preview 7.75 m/s^2 (falls
  // at 8), LQSI 12 m/s^2 (falls at 13, beyond g). 9 m/s^2: below g, the ground force at the top of
  // a swing is 8 % of the weight.
  const OpenLoopWalk lqsi = walk(9.0, PatternGenerator::lqsi), preview = walk(9.0, PatternGenerator::preview);
  EXPECT_TRUE(lqsi.outcome.completed) << lqsi.outcome.controller_error;
  EXPECT_FALSE(lqsi.outcome.fell) << lqsi.outcome.fall_description;
  EXPECT_TRUE(preview.outcome.fell);
}

}  // namespace
}  // namespace walk::scenario
