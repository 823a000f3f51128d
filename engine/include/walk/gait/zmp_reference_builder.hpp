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

// Centre of the foot rectangle of a sole pose, in world (on the sole plane).
Eigen::Vector3d soleCenter(const GaitLimits& limits, Side side, const Pose& X_WSole);

lqsi::ZmpReference buildZmpReference(const SupportSchedule& schedule, const Footholds& footholds,
                                     const GaitLimits& limits);

}  // namespace walk::gait
