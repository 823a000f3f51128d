// The trailing heel lift tied to the ZMP reference (heel_lift.hpp).
#include <gtest/gtest.h>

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

}  // namespace
}  // namespace walk::gait
