// The trailing heel lift tied to the ZMP reference (heel_lift.hpp).
#include <gtest/gtest.h>

#include <cmath>

#include "gait_test_helpers.hpp"
#include "walk/gait/heel_lift.hpp"
#include "walk/lqsi/zmp_reference.hpp"

namespace walk::gait {
namespace {

using test::smallLimits;

// A DSP that moves the reference ZMP from the trailing foot's centre to a point 0.12 m ahead:
// the lift starts where the reference has passed the toe line (plus the margin) and not before.
TEST(HeelLift, StartsOnlyOnceTheReferenceZmpHasPassedTheTrailingToeLine) {
  const GaitLimits& L = smallLimits();
  Pose X_trail, X_stance;
  X_trail.p = Eigen::Vector3d(0.0, -0.04, 0.0);
  X_stance.p = Eigen::Vector3d(0.12, 0.04, 0.0);
  const Eigen::Vector3d c_trail = soleCenter(L, Side::Right, X_trail), c_stance = soleCenter(L, Side::Left, X_stance);
  SupportInterval dsp;
  dsp.t0_s = 1.0;
  dsp.t1_s = 1.4;
  lqsi::ZmpReference zmp(c_trail);
  zmp.hold(1.0).moveTo(c_stance, 0.4).hold(1.0);
  HeelLiftOptions o;
  o.enabled = true;
  o.min_behind_fraction = 0.1;
  o.after_zmp_passes_toe = true;
  o.toe_line_margin_m = 0.005;
  o.min_dsp_lift_s = 0.05;
  const double toe = L.foot_max_S.x() + o.toe_line_margin_m;
  const DspHeelLift lift = dspHeelLift(o, L, X_trail, X_stance, zmp, dsp);
  ASSERT_GT(lift.lift_off_pitch_rad, 0.0);
  ASSERT_GT(lift.start_fraction, 0.0);
  ASSERT_LT(lift.start_fraction, 1.0);
  // At the start and after it the reference is ahead of the line; 2 ms before it, not.
  for (double u = lift.start_fraction; u <= 1.0; u += 0.01)
    EXPECT_GT((X_trail.inverse() * zmp.position(dsp.t0_s + u * dsp.duration())).x(), toe) << u;
  EXPECT_LE((X_trail.inverse() * zmp.position(dsp.t0_s + lift.start_fraction * dsp.duration() - 2e-3)).x(), toe);
  // Too little DSP left after the crossing: the foot lifts off flat.
  o.min_dsp_lift_s = 0.9 * dsp.duration();
  const DspHeelLift flat = dspHeelLift(o, L, X_trail, X_stance, zmp, dsp);
  EXPECT_EQ(flat.lift_off_pitch_rad, 0.0);
  EXPECT_EQ(flat.start_fraction, 1.0);
  // Without the option: the fixed last dsp_fraction.
  o.after_zmp_passes_toe = false;
  const DspHeelLift fixed = dspHeelLift(o, L, X_trail, X_stance, zmp, dsp);
  EXPECT_EQ(fixed.lift_off_pitch_rad, o.lift_off_pitch_rad);
  EXPECT_DOUBLE_EQ(fixed.start_fraction, 1.0 - o.dsp_fraction);
  // A reference that never passes the line.
  lqsi::ZmpReference stays(c_trail);
  stays.hold(3.0);
  EXPECT_EQ(zmpPassesToeLine(stays, dsp, X_trail, toe), 1.0);
}

// The step-up toe roll (HeelLiftOptions::step_up_rise_fraction): a far-trailing foot below the
// stance sole rolls until its sole origin has risen by the fraction of the riser, never less than
// lift_off_pitch_rad nor more than max_lift_off_pitch_rad; level ground and steps down keep the
// fixed pitch, and the swing's peak keeps its margin over the lift-off pitch.
TEST(HeelLift, AStepUpRollsTheTrailingFootUntilItsSoleHasRisenByAShareOfTheRiser) {
  const GaitLimits& L = smallLimits();
  const double toe_x = L.foot_max_S.x();
  HeelLiftOptions o;
  o.enabled = true;
  o.min_behind_fraction = 0.5;
  o.lift_off_pitch_rad = 0.3;
  o.peak_pitch_rad = 0.4;
  o.max_lift_off_pitch_rad = 0.8;
  Pose X_trail, X_stance;
  X_trail.p = Eigen::Vector3d(0.0, -0.04, 0.0);
  auto stanceAt = [&](double z) {
    X_stance.p = Eigen::Vector3d(L.footLength(), 0.04, z);
    return X_stance;
  };
  // Off (the default): the fixed pitch whatever the riser.
  EXPECT_EQ(liftOffHeelPitch(o, L, X_trail, stanceAt(0.8 * toe_x)), 0.3);
  o.step_up_rise_fraction = 0.5;
  // A riser of 1.2 toe_x: the sole origin rises by 0.6 toe_x.
  const double pitch = liftOffHeelPitch(o, L, X_trail, stanceAt(1.2 * toe_x));
  EXPECT_NEAR(pitch, std::asin(0.6), 1e-12);
  EXPECT_NEAR(heelLiftPose(X_trail, pitch, toe_x).p.z(), 0.6 * toe_x, 1e-12);
  EXPECT_NEAR(swingPeakHeelPitch(o, pitch), pitch + 0.1, 1e-12);
  // A low riser: at least the fixed pitch; a very high one: at most the maximum.
  EXPECT_EQ(liftOffHeelPitch(o, L, X_trail, stanceAt(0.1 * toe_x)), 0.3);
  EXPECT_EQ(swingPeakHeelPitch(o, 0.3), 0.4);
  EXPECT_EQ(liftOffHeelPitch(o, L, X_trail, stanceAt(5.0 * toe_x)), 0.8);
  // Level ground and a step down: the fixed pitch.
  EXPECT_EQ(liftOffHeelPitch(o, L, X_trail, stanceAt(0.0)), 0.3);
  EXPECT_EQ(liftOffHeelPitch(o, L, X_trail, stanceAt(-1.2 * toe_x)), 0.3);
  // Not far enough behind: flat.
  X_trail.p.x() = 0.9 * L.footLength();
  EXPECT_EQ(liftOffHeelPitch(o, L, X_trail, stanceAt(1.2 * toe_x)), 0.0);
}

}  // namespace
}  // namespace walk::gait
