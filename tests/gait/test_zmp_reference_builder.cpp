// The 3D ZMP reference along the footsteps: continuity at the joins, on the stance foot in SSP.
#include <gtest/gtest.h>

#include <cmath>

#include "gait_test_helpers.hpp"
#include "walk/gait/heel_lift.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/gait/zmp_reference_builder.hpp"

using namespace walk;
using namespace walk::gait;
using namespace walk::gait::test;

namespace {

using Built = BuiltReference;
Built build(const std::string& file) { return buildReference(loadFootstepPlan(scenarioPath(file)), smallLimits()); }

}  // namespace

TEST(ZmpReferenceBuilder, StaysAtTheStanceSoleCentreDuringSsp) {
  for (const char* file : {"small_flat_10.yaml", "small_stairs.yaml", "small_slope_10deg.yaml", "small_turn_90.yaml"}) {
    SCOPED_TRACE(file);
    const Built b = build(file);
    EXPECT_NEAR(b.zmp.duration(), b.schedule.duration(), 1e-9);
    for (const SupportInterval& iv : b.schedule.intervals()) {
      if (iv.phase != SupportPhase::ssp) continue;
      const Pose& X_WS = b.footholds[static_cast<std::size_t>(iv.step)][static_cast<std::size_t>(index(iv.stance))];
      const Eigen::Vector3d centre = soleCenter(smallLimits(), iv.stance, X_WS);
      for (double u = 0.0; u <= 1.0; u += 0.1) {
        const Eigen::Vector3d p = b.zmp.position(iv.t0_s + u * iv.duration());
        EXPECT_LT((p - centre).norm(), 1e-9);
        // in the foot rectangle, on the sole plane
        const Eigen::Vector3d p_S = X_WS.inverse() * p;
        EXPECT_NEAR(p_S.z(), 0.0, 1e-9);
        EXPECT_GE(p_S.x(), smallLimits().footMin(iv.stance).x());
        EXPECT_LE(p_S.x(), smallLimits().footMax(iv.stance).x());
      }
    }
  }
}

TEST(ZmpReferenceBuilder, StartsAndEndsBetweenTheFeet) {
  const Built b = build("small_flat_10.yaml");
  const Eigen::Vector3d start = b.zmp.position(0.0), end = b.zmp.position(b.zmp.duration());
  EXPECT_NEAR(start.y(), 0.0, 1e-9);
  EXPECT_NEAR(start.x(), 0.01, 1e-9);  // foot centre 1 cm ahead of the sole frame
  EXPECT_NEAR(end.y(), 0.0, 1e-9);
  EXPECT_NEAR(end.x(), 0.46, 1e-9);
}

TEST(ZmpReferenceBuilder, HeightIsTheGroundUnderTheSupport) {
  const Built b = build("small_stairs.yaml");
  for (const SupportInterval& iv : b.schedule.intervals()) {
    if (iv.phase != SupportPhase::ssp) continue;
    const Eigen::Vector3d p = b.zmp.position(0.5 * (iv.t0_s + iv.t1_s));
    EXPECT_NEAR(p.z(), b.plan.terrain.groundHeight(p.x(), p.y(), p.z() + 1e-3), 1e-9);
  }
}

TEST(ZmpReferenceBuilder, IsC2AcrossEveryJoin) {
  // Second differences at a fine step are continuous across every segment boundary: the
  // jump of the second derivative between the two sides of a join vanishes as h -> 0.
  const Built b = build("small_stairs.yaml");
  const double h = 1e-4;
  auto acc = [&](double t) -> Eigen::Vector3d {
    return (b.zmp.position(t + h) - 2.0 * b.zmp.position(t) + b.zmp.position(t - h)) / (h * h);
  };
  double peak_acc = 0.0;
  for (const SupportInterval& iv : b.schedule.intervals()) {
    for (double t : {iv.t0_s, iv.t1_s}) {
      if (t <= 2 * h || t >= b.zmp.duration() - 2 * h) continue;
      const Eigen::Vector3d v_minus = b.zmp.velocity(t - 1e-9), v_plus = b.zmp.velocity(t + 1e-9);
      EXPECT_LT((v_plus - v_minus).norm(), 1e-6) << "velocity jump at t = " << t;
      EXPECT_LT((acc(t + 2 * h) - acc(t - 2 * h)).norm(), 1e-3) << "acceleration jump at t = " << t;
    }
  }
  for (double t = h; t < b.zmp.duration() - h; t += 0.01) peak_acc = std::max(peak_acc, acc(t).norm());
  EXPECT_GT(peak_acc, 1.0);  // the reference does move (so the join checks are not trivial)
}

// ZmpShiftOptions: before a far-trailing lift-off (the stairs' risers) the DSP moves the ZMP only
// to a point behind the stance sole's centre, and the SSP sweeps it on to the centre; the steps
// whose trailing foot is close (the first step from the feet side by side) are unchanged.
TEST(ZmpReferenceBuilder, KeepsTheZmpBackBeforeAFarTrailingLiftOff) {
  const GaitLimits& L = smallLimits();
  const FootstepPlan plan = loadFootstepPlan(scenarioPath("small_stairs.yaml"));
  const SupportSchedule schedule(plan);
  const Footholds f = resolveFootholds(plan, initialFeet(plan, L));
  ZmpShiftOptions shift;
  shift.rear_fraction = 0.2;
  const lqsi::ZmpReference plain = buildZmpReference(schedule, f, L);
  const lqsi::ZmpReference shifted = buildZmpReference(schedule, f, L, shift);
  int rear = 0;
  for (const SupportInterval& iv : schedule.intervals()) {
    if (iv.phase != SupportPhase::ssp) continue;
    const auto& feet = f[static_cast<std::size_t>(iv.step)];
    const Pose& S = feet[static_cast<std::size_t>(index(iv.stance))];
    const Pose& A = feet[static_cast<std::size_t>(index(otherSide(iv.stance)))];
    const bool far = -(S.inverse() * A.p).x() > shift.min_behind_fraction * L.footLength();
    const Eigen::Vector3d centre = soleCenter(L, iv.stance, S);
    const Eigen::Vector3d p0 = shifted.position(iv.t0_s), p_end = shifted.position(iv.t1_s);
    EXPECT_LT((p_end - centre).norm(), 1e-9);  // at the centre by the end of the SSP
    if (far && iv.step > 0) {
      ++rear;
      EXPECT_NEAR((S.inverse() * p0).x(), L.footCenter(iv.stance).x() - shift.rear_fraction * L.footLength(), 1e-9);
      EXPECT_NEAR((S.inverse() * p0).y(), L.footCenter(iv.stance).y(), 1e-9);
    } else {
      EXPECT_LT((p0 - plain.position(iv.t0_s)).norm(), 1e-9);
    }
  }
  EXPECT_GE(rear, 4);
}

// ZmpShiftOptions' toe-line crossing: in the DSP before a far-trailing swing the reference is
// toe_cross_margin_m ahead of the trailing toe line (at the trailing sole's height) at
// toe_cross_fraction of the DSP and stays ahead after it, so HeelLiftOptions::after_zmp_passes_toe
// starts the lift there; the SSPs and the other DSPs are unchanged, and the end of every DSP too.
TEST(ZmpReferenceBuilder, CrossesTheTrailingToeLineEarlyBeforeAHeelLift) {
  const GaitLimits& L = smallLimits();
  const FootstepPlan plan = loadFootstepPlan(scenarioPath("small_stairs.yaml"));
  const SupportSchedule schedule(plan);
  const Footholds f = resolveFootholds(plan, initialFeet(plan, L));
  ZmpShiftOptions shift;
  shift.toe_cross_fraction = 0.3;
  shift.toe_cross_margin_m = 0.005;
  const lqsi::ZmpReference plain = buildZmpReference(schedule, f, L);
  const lqsi::ZmpReference crossing = buildZmpReference(schedule, f, L, shift);
  const int last_step = static_cast<int>(f.size()) - 2;
  const double toe_x = L.foot_max_S.x() + shift.toe_cross_margin_m;
  int crossed = 0;
  for (const SupportInterval& iv : schedule.intervals()) {
    EXPECT_LT((crossing.position(iv.t1_s) - plain.position(iv.t1_s)).norm(), 1e-9);
    if (iv.phase == SupportPhase::ssp || iv.step < 0 || iv.step >= last_step) {
      for (double u = 0.0; u <= 1.0; u += 0.25) {
        const double t = iv.t0_s + u * iv.duration();
        EXPECT_LT((crossing.position(t) - plain.position(t)).norm(), 1e-9) << t;
      }
      continue;
    }
    const auto& feet = f[static_cast<std::size_t>(iv.step + 1)];
    const Pose& S = feet[static_cast<std::size_t>(index(iv.stance))];
    const Pose& A = feet[static_cast<std::size_t>(index(otherSide(iv.stance)))];
    if (-(S.inverse() * A.p).x() <= shift.toe_cross_min_behind_fraction * L.footLength()) continue;
    ++crossed;
    const Eigen::Vector3d p_A = A.inverse() * crossing.position(iv.t0_s + shift.toe_cross_fraction * iv.duration());
    EXPECT_NEAR(p_A.x(), toe_x, 1e-9);
    EXPECT_NEAR(p_A.z(), 0.0, 1e-9);  // on the trailing sole's plane
    for (double u = 0.0; u <= 1.0; u += 0.02) {  // behind the line before the crossing, ahead after it
      const double x = (A.inverse() * crossing.position(iv.t0_s + u * iv.duration())).x();
      if (u < shift.toe_cross_fraction) {
        EXPECT_LE(x, toe_x + 1e-9) << u;
      }
      if (u > shift.toe_cross_fraction) {
        EXPECT_GT(x, toe_x) << u;
      }
    }
    EXPECT_LE(zmpPassesToeLine(crossing, iv, A, toe_x - 1e-9), shift.toe_cross_fraction + 0.01);  // its 1 ms grid
    EXPECT_GT(zmpPassesToeLine(plain, iv, A, toe_x - 1e-6), shift.toe_cross_fraction + 0.1);
  }
  EXPECT_GE(crossed, 4);
}
