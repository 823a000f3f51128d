#pragma once
// Servo gains of the robot's joint servos, scaled to the robot by each joint's effort limit
// (what the controller writes with every hw::JointCommand):
//   kp_j = effort_max_j / saturation_error_rad     (the servo saturates at this position error)
//   kd_j = kp_j * damping_time_s                   (a position error decays over about kd / kp)
// Defaults 0.1 rad and 0.05 s give, for the small robot, kp = 25 N m/rad in the legs (18 hip yaw),
// 12 arms, 8 neck, kd = 1.25 / 0.6 / 0.4 N m s/rad; for the adult kp = 3000 / 2500 / 1500 N m/rad
// in the legs, 1000-600 arms, 200 wrists, 10 fingers; kd = kp / 20. (0.05 s damps the adult's
// whole-body sway over the ankles within about 2 s; 0.02 s leaves it ringing for many seconds.)
// The simulator's explicit-servo variant is walk::sim::explicitServoGains (sim/joint_gains.hpp).
#include <Eigen/Core>

#include "walk/model/model.hpp"

namespace walk::hw {

struct GainParams {
  double saturation_error_rad = 0.1;
  double damping_time_s = 0.05;
  // sim::explicitServoGains only:
  double damping_ratio = 0.7;
  double max_step_phase = 0.5;  // h_max = w dt
};

struct JointGains {
  Eigen::VectorXd kp;                 // [N m/rad], model order
  Eigen::VectorXd kd;                 // [N m s/rad]
  Eigen::VectorXd effective_inertia;  // I_j [kg m^2] (sim::explicitServoGains only, else empty)
};

// Throws std::invalid_argument for non-positive parameters.
void validateGainParams(const GainParams& params);
JointGains servoGains(const Model& model, const GainParams& params = {});

}  // namespace walk::hw
