#pragma once
// The simulated backend of hw::MotorInterface: the joint servo of every motor node, run at the
// physics rate (section 7.2: the node runs its PID far faster than the 5 ms control cycle).
//
// write() latches the command; applyTorques(), called before every physics step, applies
//     tau_j = clamp(kp_j (q_target_j - q_j) + kd_j (q_dot_target_j - q_dot_j) + tau_ff_j, +-effort_max_j)
// in one of two ways:
//   ServoMode::Implicit (default): through the joint's ServoConstraint, with q and q_dot taken at
//     the end of the step (servo_constraint.hpp): stable for any gains;
//   ServoMode::Explicit: with World::addJointTorque, q and q_dot taken at the start of the step
//     (the textbook discrete servo; stable only for gains within explicitServoGains()).
// read() returns encoder positions (optionally quantised to resolution_rad and with Gaussian
// noise), velocities (optional noise) and the torques applied in the last physics step, with the
// fault bits kFaultTorqueSaturated / kFaultAtPositionLimit. No allocation after construction.
#include <random>

#include "walk/hw/motor_interface.hpp"
#include "walk/sim/world.hpp"

namespace walk::sim {

enum class ServoMode { Implicit, Explicit };

struct MotorParams {
  ServoMode mode = ServoMode::Implicit;
  double resolution_rad = 0.0;     // encoder quantisation step; 0 = none
  double position_noise_rad = 0.0; // encoder noise, Gaussian standard deviation
  double velocity_noise_rad_s = 0.0;
  unsigned seed = 1;
};

class SimulatedMotors final : public hw::MotorInterface {
 public:
  explicit SimulatedMotors(World& world, const MotorParams& params = {});

  int numJoints() const override { return n_; }
  void read(hw::JointState& state) override;
  void write(const hw::JointCommand& command) override;

  // Once per physics step, before World::step().
  void applyTorques();

  const hw::JointCommand& command() const { return command_; }
  const Eigen::VectorXd& effortLimits() const { return effort_max_; }
  ServoMode mode() const { return params_.mode; }

 private:
  double appliedTorque(int j);

  World& world_;
  int n_;
  MotorParams params_;
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  hw::JointCommand command_;
  Eigen::VectorXd effort_max_, q_min_, q_max_;
  Eigen::VectorXd tau_explicit_;  // torques added with addJointTorque in the last step
};

}  // namespace walk::sim
