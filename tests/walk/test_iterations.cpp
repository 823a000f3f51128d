// Fig. 3-4 / 3-7: IK iterations of the F-Jacobian (3-9)/(3-39) and of the conventional
// block-diagonal Jacobian (3-1) on the same 10-step flat walk of the small robot (5 ms samples),
// with the same task targets (stance-foot orientation, swing-foot pose and COG from the gait,
// hands from the planned walk) and the "acceptable error" rule (walk/gait/ik_iteration_study.hpp).
#include <gtest/gtest.h>

#include <cstdio>

#include "walk/gait/ik_iteration_study.hpp"
#include "walk_test_helpers.hpp"

namespace walk::gait {
namespace {

const test::Walk& flatWalk() {
  static const test::Walk w = [] {
    WalkPlannerOptions options;
    options.limb_frames = {"l_hand", "r_hand"};
    return test::runWalk(test::robot("small"), loadFootstepPlan(test::planPath("small_flat_10.yaml")), options);
  }();
  return w;
}

TEST(IkIterations, FJacobianNeedsOneIterationPerSampleAndFewerThanTheConventional) {
  const Model& model = test::robot("small");
  const test::Walk& w = flatWalk();
  ASSERT_TRUE(w.plan.success) << w.plan.message;
  const double leg = w.limits.leg_length_m;
  const IkIterationCount f = countIkIterations(model, w.gait, w.plan, ik::JacobianForm::FixedFoot, 2e-4, leg);
  const IkIterationCount c = countIkIterations(model, w.gait, w.plan, ik::JacobianForm::Conventional, 2e-4, leg);
  ASSERT_TRUE(f.success) << f.message;
  // The conventional iteration is not asserted to converge everywhere: depending on the gait it
  // drifts onto the swing ankle's pitch limit at some samples (docs/IK.md), which are then counted
  // at the 200-iteration cap. The bound below also holds over the samples it does converge at.
  const double ratio = static_cast<double>(f.total) / c.total;
  std::printf("acceptable error 0.2 mm over %d samples: F-Jacobian %d iterations (max %d per sample after two steps), "
              "conventional %d (max %d per sample): F / conventional = %.2f%% (%.2f%% saved)\n",
              f.samples, f.total, f.max_after_two_steps, c.total, c.max_per_sample, 100.0 * ratio, 100.0 * (1.0 - ratio));
  EXPECT_LE(f.max_after_two_steps, 1);
  EXPECT_LE(ratio, 0.40);
  int f_ok = 0, c_ok = 0;
  for (std::size_t k = 0; k < c.per_sample.size(); ++k)
    if (c.per_sample[k] < 200) f_ok += f.per_sample[k], c_ok += c.per_sample[k];
  std::printf("conventional: %d samples not converged%s%s; over the %d it converged at: F %d vs conventional %d = %.2f%%\n",
              c.failed_samples, c.success ? "" : ", first: ", c.message.c_str(), c.samples - c.failed_samples, f_ok, c_ok,
              100.0 * f_ok / c_ok);
  EXPECT_LE(f_ok, 0.40 * c_ok);
  // Fig. 3-4: per plan step (initial DSP, steps 0..9, final DSP), the F-Jacobian never more.
  ASSERT_EQ(f.per_step.size(), c.per_step.size());
  for (std::size_t i = 0; i < f.per_step.size(); ++i) EXPECT_LE(f.per_step[i], c.per_step[i]) << "step " << static_cast<int>(i) - 1;
}

TEST(IkIterations, FJacobianNeedsFewerIterationsAtEveryAcceptableError) {
  // Fig. 3-7: total iterations vs acceptable error, 2 mm .. 0.0002 mm; one gait and one plan.
  const Model& model = test::robot("small");
  const test::Walk& w = flatWalk();
  ASSERT_TRUE(w.plan.success) << w.plan.message;
  std::printf("acceptable error [mm]  F-Jacobian  conventional\n");
  int previous_f = 0;
  for (const double tol_mm : {2.0, 0.2, 0.02, 0.002, 0.0002}) {
    const IkIterationCount f = countIkIterations(model, w.gait, w.plan, ik::JacobianForm::FixedFoot, tol_mm * 1e-3, w.limits.leg_length_m);
    const IkIterationCount c = countIkIterations(model, w.gait, w.plan, ik::JacobianForm::Conventional, tol_mm * 1e-3, w.limits.leg_length_m);
    EXPECT_TRUE(f.success) << f.message;
    // The conventional iteration does not reach the two tightest tolerances at every sample
    // (docs/IK.md); such a sample is counted at the 200-iteration cap, so this is not asserted.
    std::printf("%10.4f %14d %12d  (conventional: %d samples not converged%s%s)\n", tol_mm, f.total, c.total,
                c.failed_samples, c.success ? "" : ", first: ", c.message.c_str());
    EXPECT_LT(f.total, c.total) << tol_mm << " mm";
    EXPECT_GE(f.total, previous_f) << "a tighter tolerance needs at least as many iterations, " << tol_mm << " mm";
    previous_f = f.total;
  }
}

TEST(IkIterations, RejectsAPlanThatDoesNotMatchTheGait) {
  const Model& model = test::robot("small");
  const test::Walk& w = flatWalk();
  WalkPlan shorter = w.plan;
  shorter.q.pop_back();
  shorter.t_s.pop_back();
  EXPECT_THROW(countIkIterations(model, w.gait, shorter, ik::JacobianForm::FixedFoot, 2e-4, 0.2), std::invalid_argument);
}

}  // namespace
}  // namespace walk::gait
