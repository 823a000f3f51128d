// The 3D ZMP reference along the footsteps (section 7.3, Fig. 4-20): held at the centre of the
// stance sole during each SSP, moved to the next stance sole during each DSP, joined by the
// 9th-degree polynomials of walk::lqsi::ZmpReference; z is the ground height under the support
// (the sole centre on the terrain, tilted soles included).
//   initial DSP: first half at the middle of the initial feet, second half moving onto the
//                first stance foot;
//   after the last step: moving to the middle of the final feet, held through the final DSP.
#pragma once

#include "walk/gait/foot_pose.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/support_schedule.hpp"
#include "walk/lqsi/zmp_reference.hpp"

namespace walk::gait {

// Far-trailing steps (stairs, the step onto a ramp): when the foot that swings next lifts off
// more than min_behind_fraction x foot length behind the stance foot (in the stance sole frame),
// the DSP before that swing moves the ZMP only to a point rear_fraction x foot length behind
// the stance sole's centre, and the SSP moves it on to the centre (a 9th-degree join over
// sweep_fraction of the SSP, then held). The COG, following the ZMP, stays back over the
// trailing foot at lift-off, so the trailing leg (its ankle dorsiflexion) is less stretched.
// rear_fraction = 0: the reference of section 7.3 (held at the centre through the SSP).
struct ZmpShiftOptions {
  double rear_fraction = 0.0;
  double min_behind_fraction = 0.9;
  double sweep_fraction = 0.6;
  // Toe-line crossing before a trailing heel lift (off while toe_cross_fraction = 0): in the DSP
  // before a swing whose foot lifts off more than toe_cross_min_behind_fraction x foot length
  // behind the stance foot (the heel-lift rule, HeelLiftOptions::min_behind_fraction) and, with
  // toe_cross_min_drop_m > 0, at least that much above it (steps down only), the reference first
  // moves along its path to the point toe_cross_margin_m ahead of the trailing foot's toe line
  // (at the height of the trailing sole's plane)
  // (a heel-lifted foot supports on that line only) over the first toe_cross_fraction of the DSP,
  // then on to its target over the rest. With HeelLiftOptions::after_zmp_passes_toe the heel lift
  // then starts there (heel_lift.hpp) and takes the rest of the DSP.
  double toe_cross_fraction = 0.0;
  double toe_cross_margin_m = 0.02;
  double toe_cross_min_behind_fraction = 0.9;
  double toe_cross_min_drop_m = 0.0;
  // > 0: the crossing only where the trailing sole is at least this far above or below the next
  // stance sole (|z| in the stance sole frame: steps up and down of stairs and blocks), not on
  // level ground, where a trailing foot lifts off flat (HeelLiftOptions::flat_lift_off_on_level_ground).
  double toe_cross_min_height_change_m = 0.0;
};

// Centre of the foot rectangle of a sole pose, in world (on the sole plane).
Eigen::Vector3d soleCenter(const GaitLimits& limits, Side side, const Pose& X_WSole);

lqsi::ZmpReference buildZmpReference(const SupportSchedule& schedule, const Footholds& footholds,
                                     const GaitLimits& limits);
lqsi::ZmpReference buildZmpReference(const SupportSchedule& schedule, const Footholds& footholds,
                                     const GaitLimits& limits, const ZmpShiftOptions& shift);

}  // namespace walk::gait
