#pragma once
// Default servo gains of the simulated motors, scaled to the robot by each joint's effort limit.
//
// servoGains (for ServoMode::Implicit, the default):
//   kp_j = effort_max_j / saturation_error_rad     (the servo saturates at this position error)
//   kd_j = kp_j * damping_time_s                   (a position error decays over about kd / kp)
// Defaults 0.1 rad and 0.05 s give, for the small robot, kp = 25 N m/rad in the legs (18 hip yaw),
// 12 arms, 8 neck, kd = 1.25 / 0.6 / 0.4 N m s/rad; for the adult kp = 3000 / 2500 / 1500 N m/rad
// in the legs, 1000-600 arms, 200 wrists, 10 fingers; kd = kp / 20. (0.05 s damps the adult's
// whole-body sway over the ankles within about 2 s; 0.02 s leaves it ringing for many seconds.)
//
// explicitServoGains (for ServoMode::Explicit): the same kp, limited so that the PD law evaluated
// once per physics step stays stable:
//   kp_j <= I_j (h_max / dt)^2,   kd_j = 2 zeta sqrt(kp_j I_j),
// I_j = 1 / sum_k |M^-1_jk| (joints k) at the robot's current posture in the world (floating or
// fixed base): not more than the joint's own 1 / (M^-1)_jj, and by Gershgorin a bound for the
// coupled joints' fastest mode. M^-1 comes from Bullet's own articulated-body solver. The spring-damper stepped with semi-implicit Euler is stable for
// 4 - h^2 - 4 zeta h > 0; h_max = 0.5, zeta = 0.7 keep a margin for the coupling between joints.
// These gains damp the swing of a light link but hardly the whole-body sway of a standing robot.
#include <Eigen/Core>

#include "walk/model/model.hpp"

namespace walk::sim {

class World;

struct GainParams {
  double saturation_error_rad = 0.1;
  double damping_time_s = 0.05;
  // explicitServoGains only:
  double damping_ratio = 0.7;
  double max_step_phase = 0.5;  // h_max = w dt
};

struct JointGains {
  Eigen::VectorXd kp;                 // [N m/rad], model order
  Eigen::VectorXd kd;                 // [N m s/rad]
  Eigen::VectorXd effective_inertia;  // I_j [kg m^2] (explicitServoGains only, else empty)
};

// Throws std::invalid_argument for non-positive parameters.
JointGains servoGains(const Model& model, const GainParams& params = {});
// Reads the robot's current posture from `world` (place it first).
JointGains explicitServoGains(World& world, const GainParams& params = {});

}  // namespace walk::sim
