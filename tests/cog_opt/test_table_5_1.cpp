// Section 5.4 on the adult robot: Table 5-1's walk with the section 5.4 weights. The best constant
// c_z (Fig. 5-4, found by a scan) is an interior optimum with the knees bent; from it the
// optimiser converges to a c_z that is cheaper and, over the two strides (the dissertation's
// training window, 2-6 s), higher on average; joints stay inside their limits.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numeric>

#include "cog_opt_test_helpers.hpp"
#include "walk/cog_opt/cz_database_build.hpp"
#include "walk/cog_opt/cz_optimizer.hpp"
#include "walk/cog_opt/knee_reach.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/leg_reach.hpp"

namespace walk::cog_opt {
namespace {

struct ConstantScan {
  double best_cz_m = 0.0, best_cost = std::numeric_limits<double>::infinity();
  double highest_feasible_cz_m = 0.0;
};

// Cost of constant c_z over [lo, hi] in steps of `step` (Fig. 5-4, blue curve).
void scanConstant(CzPipeline& pipe, double lo, double hi, double step, ConstantScan& s, bool print) {
  std::vector<double> cz(static_cast<std::size_t>(pipe.samples()));
  for (double c = lo; c <= hi + 1e-9; c += step) {
    std::fill(cz.begin(), cz.end(), c);
    const CzEvaluation& e = pipe.evaluate(cz);
    if (print)
      std::printf("constant c_z %.3f m: %s cost %.6g (tau %.6g, H %.6g)\n", c, e.ok ? "" : "FAILS", e.cost, e.torque_cost, e.limit_cost);
    if (!e.ok) continue;
    s.highest_feasible_cz_m = std::max(s.highest_feasible_cz_m, c);
    if (e.cost < s.best_cost) s.best_cost = e.cost, s.best_cz_m = c;
  }
}

double minKnee(const Model& model, const CzPipeline& pipe) {
  double m = std::numeric_limits<double>::infinity();
  for (const Eigen::VectorXd& q : pipe.q())
    for (int side = 0; side < 2; ++side) m = std::min(m, q(Model::qIndex(model.legs[side].body[static_cast<int>(LegJoint::KneePitch)])));
  return m;
}

// Without the gait's leg-reach bound (CzPipelineOptions::reach_margin_m < 0): the shape of Fig. 5-4.
TEST(Table51, OptimisedHeightIsHigherAndCheaperThanTheBestConstant) {
  const Model& model = test::adultRobot();
  CzPipelineOptions po;
  po.reach_margin_m = -1.0;
  CzPipeline pipe(model, test::table51Plan(), po);
  const auto n = static_cast<std::size_t>(pipe.samples());
  // Fig. 5-4: coarse scan, then 1 mm steps around the best.
  ConstantScan coarse;
  scanConstant(pipe, 0.62, 0.77, 0.01, coarse, true);
  ASSERT_TRUE(std::isfinite(coarse.best_cost));
  ConstantScan fine;
  scanConstant(pipe, coarse.best_cz_m - 0.009, coarse.best_cz_m + 0.009, 0.001, fine, false);
  const double best_cz = fine.best_cz_m, best_cost = fine.best_cost;
  // An interior optimum: both neighbours (1 mm) are feasible and dearer, and the knees stay bent.
  std::vector<double> cz(n, best_cz);
  ASSERT_TRUE(pipe.evaluate(cz).ok);
  const double knee_at_best = minKnee(model, pipe);
  for (double d : {-0.001, 0.001}) {
    std::fill(cz.begin(), cz.end(), best_cz + d);
    const CzEvaluation& e = pipe.evaluate(cz);
    ASSERT_TRUE(e.ok) << "neighbour " << best_cz + d << " m of the best constant fails: " << e.message;
    EXPECT_GT(e.cost, best_cost) << best_cz + d;
  }
  EXPECT_GT(knee_at_best, 0.15) << "the best constant c_z straightens a knee to " << knee_at_best << " rad";

  const CzOptimizationResult r = optimizeCz(pipe, best_cz);
  for (std::size_t i = 0; i < r.cost_per_iteration.size(); ++i)
    std::printf("iteration %zu cost %.8g (tau %.8g, H %.8g)\n", i, r.cost_per_iteration[i], r.torque_cost_per_iteration[i],
                r.limit_cost_per_iteration[i]);
  EXPECT_TRUE(r.converged) << r.message;
  for (std::size_t i = 1; i < r.cost_per_iteration.size(); ++i) EXPECT_LE(r.cost_per_iteration[i], r.cost_per_iteration[i - 1]);
  const double last = r.cost_per_iteration.back();
  // Means over the whole walk and over the two strides (first lift-off to the final DSP).
  const auto& iv = pipe.gait().schedule.intervals();
  const double t0 = iv[1].t0_s, t1 = iv.back().t0_s;
  double sum_walk = 0.0;
  int count_walk = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const double t = static_cast<double>(k) * pipe.dt();
    if (t >= t0 - 1e-9 && t <= t1 + 1e-9) sum_walk += r.cz_m[k], ++count_walk;
  }
  const double mean_strides = sum_walk / count_walk;
  const double mean_all = std::accumulate(r.cz_m.begin(), r.cz_m.end(), 0.0) / static_cast<double>(n);
  std::printf("best constant %.3f m (highest feasible %.3f m, min knee %.3f rad) cost %.6g\n", best_cz, fine.highest_feasible_cz_m,
              knee_at_best, best_cost);
  std::printf("optimised: cost %.6g (%.2f%% cheaper) after %zu iterations, %d evaluations; mean c_z %.4f m over %.1f-%.1f s, "
              "%.4f m over the whole walk\n",
              last, 100.0 * (best_cost - last) / best_cost, r.cost_per_iteration.size() - 1, r.evaluations, mean_strides, t0, t1, mean_all);
  EXPECT_LT(last, best_cost);
  EXPECT_GT(mean_strides, best_cz);
  // Joints strictly inside their limits at every sample (the pipeline's final evaluate is the optimum).
  const CzEvaluation& e = pipe.evaluate(r.cz_m);
  ASSERT_TRUE(e.ok) << e.message;
  for (const Eigen::VectorXd& q : pipe.q())
    for (int i = 0; i < model.nq(); ++i) {
      const JointLimits& lim = model.bodies[Model::bodyOfQ(i)].limits;
      EXPECT_TRUE(q(i) > lim.q_min_rad && q(i) < lim.q_max_rad) << model.bodies[Model::bodyOfQ(i)].joint_name;
    }
  std::printf("optimised min knee %.3f rad\n", minKnee(model, pipe));
}

// With the leg-reach bound from the leg geometry (the default, knee_reach.hpp): the supporting
// knees keep CzPipelineOptions::knee_margin_rad and the gait's reach check with that margin's
// factor holds, so the optimum is a plan a GaitGenerator with kneeMarginLimitFactors accepts. At
// 0.25 rad the bound is not what decides the optimum: the best constant and the optimum are those
// of the cost (5-1) (the unbounded test above), cheaper and higher over the strides. The old
// check (0.97 x leg length, the GaitLimitFactors default) would reject that optimum.
TEST(Table51, OptimisedHeightRespectsTheKneeMarginReachBound) {
  const Model& model = test::adultRobot();
  CzPipeline pipe(model, test::table51Plan());
  const double margin = pipe.options().knee_margin_rad;
  const gait::GaitLimits& limits = pipe.limits();
  EXPECT_NEAR(limits.reject_hip_to_sole_m, gait::gaitLimitsFromModel(model, kneeMarginLimitFactors(model, margin)).reject_hip_to_sole_m,
              1e-12);
  const CzConstantScan scan = bestConstantCz(pipe, limits.zero_posture_cog_height_m);
  // The straight-leg height is beyond the bound, with the reason named.
  std::vector<double> cz(static_cast<std::size_t>(pipe.samples()), limits.zero_posture_cog_height_m - 0.002);
  const CzEvaluation& beyond = pipe.evaluate(cz);
  EXPECT_FALSE(beyond.ok);
  EXPECT_TRUE(beyond.message.find("beyond the gait's reach") != std::string::npos ||
              beyond.message.find("knee margin") != std::string::npos)
      << beyond.message;
  const CzOptimizationResult r = optimizeCz(pipe, scan.best_cz_m);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LT(r.cost_per_iteration.back(), scan.best_cost);
  const CzEvaluation& e = pipe.evaluate(r.cz_m);
  ASSERT_TRUE(e.ok) << e.message;
  const auto& iv = pipe.gait().schedule.intervals();
  double sum = 0.0, worst = 0.0, min_knee = INFINITY;
  int count = 0;
  for (int k = 0; k < pipe.samples(); ++k) {
    const auto ku = static_cast<std::size_t>(k);
    const gait::GaitSample& s = pipe.gait().samples[ku];
    if (s.t_s >= iv[1].t0_s - 1e-9 && s.t_s <= iv.back().t0_s + 1e-9) sum += r.cz_m[ku], ++count;
    for (Side leg : {Side::Left, Side::Right}) {
      if (s.phase == gait::SupportPhase::ssp && leg != s.stance) continue;
      const Eigen::Vector3d p(pipe.cogX()[ku], pipe.cogY()[ku], r.cz_m[ku]);
      worst = std::max(worst, gait::hipToSoleDistance(limits, leg, s.sole(leg).p, p, s.yaw_WPelvis_rad));
      const int b = model.legs[static_cast<std::size_t>(index(leg))].body[static_cast<int>(LegJoint::KneePitch)];
      min_knee = std::min(min_knee, pipe.q()[ku](Model::qIndex(b)) - model.bodies[static_cast<std::size_t>(b)].limits.q_min_rad);
    }
  }
  const double mean_strides = sum / count;
  std::printf("knee-margin bound (%.3f rad, reach check %.4f m = %.4f x leg length): best constant %.4f m cost %.6g; optimum cost "
              "%.6g, mean c_z %.4f m over the strides; largest hip-to-sole %.4f m (old check %.4f m), supporting knees >= %.3f rad\n",
              margin, limits.reject_hip_to_sole_m, limits.reject_hip_to_sole_m / limits.leg_length_m, scan.best_cz_m, scan.best_cost,
              r.cost_per_iteration.back(), mean_strides, worst, gait::gaitLimitsFromModel(model).reject_hip_to_sole_m, min_knee);
  EXPECT_GT(mean_strides, scan.best_cz_m);
  EXPECT_LE(worst, limits.reject_hip_to_sole_m - pipe.options().reach_margin_m);
  EXPECT_GE(min_knee, margin);
  EXPECT_GT(worst, gait::gaitLimitsFromModel(model).reject_hip_to_sole_m);
  EXPECT_NO_THROW(gait::GaitGenerator(limits).generate(toProfilePlan(test::table51Plan(), r.knot_t_s, r.knot_cz_m)));
}

}  // namespace
}  // namespace walk::cog_opt
