#pragma once
// The ZMP measured by the two ankle force/torque sensors (section 7.3.3).
//
// Each foot's centre of pressure (COP) lies in its sole plane: with the wrench (f_S, tau_S) of the
// ground on the foot moved to the sole origin S and written in sole axes,
//     cop_S = (-tau_Sy / f_Sz, tau_Sx / f_Sz, 0).
// The ZMP of both feet is the COP average weighted by the normal forces,
//     p_W = (f_Lz cop_L + f_Rz cop_R) / (f_Lz + f_Rz),
// taken over the feet in contact.
#include <Eigen/Core>

#include "walk/model/pose.hpp"

namespace walk::sim {

struct FootCop {
  Eigen::Vector3d cop_W = Eigen::Vector3d::Zero();
  double normal_force_N = 0.0;  // f_Sz, along the sole normal
};

// The wrench (force f_A, moment tau_A about the sensor origin, both in sensor axes A) of a sensor
// at X_WA, and the sole frame X_WS of the same foot.
FootCop footCop(const Pose& X_WA, const Pose& X_WS, const Eigen::Vector3d& f_A, const Eigen::Vector3d& tau_A);

// Combined ZMP of the feet whose `in_contact` is true; valid = false when no foot is in contact.
struct MeasuredZmp {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  bool valid = false;
};
MeasuredZmp measuredZmp(const FootCop cops[2], const bool in_contact[2]);

}  // namespace walk::sim
