#pragma once
// Servo gains of the simulated motors: servoGains (ServoMode::Implicit, the default) is
// hw::servoGains (walk/hw/servo_gains.hpp).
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

#include "walk/hw/servo_gains.hpp"
#include "walk/model/model.hpp"

namespace walk::sim {

class World;

using hw::GainParams;
using hw::JointGains;
using hw::servoGains;

// Throws std::invalid_argument for non-positive parameters.
// Reads the robot's current posture from `world` (place it first).
JointGains explicitServoGains(World& world, const GainParams& params = {});

}  // namespace walk::sim
