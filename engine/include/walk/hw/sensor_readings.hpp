#pragma once
// What the robot's sensors report once per control cycle (hw::RobotInterface::read), whichever
// robot fills it (the simulated one, walk::sim::Sensors; the CAN robot):
//  - a 6-axis force/torque sensor in each ankle (section 7.3.3). Sensor frame A = the foot body's
//    frame (origin on the crossing ankle pitch / roll axes, axes of the foot). It measures the
//    wrench of the ground on the foot, moment about A, in A axes (filtered);
//  - the COP of each foot, its contact state and the measured ZMP of both feet (below), from the
//    filtered wrenches;
//  - an IMU: orientation R_WImu, angular velocity in IMU axes and the specific force
//    f_I = R_WI^T (a_W - g_W) (at rest it reads +g upward).
//
// The measured ZMP (section 7.3.3): each foot's centre of pressure (COP) lies in its sole plane:
// with the wrench (f_S, tau_S) of the ground on the foot moved to the sole origin S, in sole axes,
//     cop_S = (-tau_Sy / f_Sz, tau_Sx / f_Sz, 0).
// The ZMP of both feet is the COP average weighted by the normal forces,
//     p_W = (f_Lz cop_L + f_Rz cop_R) / (f_Lz + f_Rz),
// taken over the feet in contact.
#include <array>

#include <Eigen/Core>

#include "walk/model/pose.hpp"

namespace walk::hw {

struct Wrench {
  Eigen::Vector3d force = Eigen::Vector3d::Zero();   // [N]
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();  // [N m]
};

struct FootCop {
  Eigen::Vector3d cop_W = Eigen::Vector3d::Zero();
  double normal_force_N = 0.0;  // f_Sz, along the sole normal
};

// Combined ZMP of the feet in contact; valid = false when no foot is in contact.
struct MeasuredZmp {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  bool valid = false;
};

struct SensorReadings {
  double t_s = 0.0;
  std::array<Wrench, 2> ft_A;          // filtered F/T readings, sensor axes (index(Side))
  std::array<Pose, 2> X_WA;            // sensor frames
  std::array<FootCop, 2> cop;          // per foot, from the filtered readings
  std::array<bool, 2> in_contact{};    // normal force above the contact threshold
  MeasuredZmp zmp;                     // both feet
  Eigen::Matrix3d R_WImu = Eigen::Matrix3d::Identity();
  Eigen::Vector3d omega_Imu = Eigen::Vector3d::Zero();           // [rad/s]
  Eigen::Vector3d specific_force_Imu = Eigen::Vector3d::Zero();  // [m/s^2]
};

// The COP of the wrench (force f_A, moment tau_A about the sensor origin, both in sensor axes A)
// of a sensor at X_WA, in the sole frame X_WS of the same foot.
FootCop footCop(const Pose& X_WA, const Pose& X_WS, const Eigen::Vector3d& f_A, const Eigen::Vector3d& tau_A);
// The ZMP of the feet whose `in_contact` is true.
MeasuredZmp measuredZmp(const FootCop cops[2], const bool in_contact[2]);

}  // namespace walk::hw
