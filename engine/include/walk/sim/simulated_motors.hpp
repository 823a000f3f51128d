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
//
// Perturbations (campaigns, issue 21):
//   command_delay_s: a pure transport delay of the joint commands (the bus and the motor node's
//     set-point FIFO): a command written at physics step k is applied from step k + D on,
//     D = command_delay_s / dt (a whole number of physics steps, else the constructor throws).
//     The pending commands are kept in a ring of D + 2 commands allocated at construction; the
//     first command written is applied at once (the robot held it before t = 0) until the next
//     one has aged by the delay. 0 = the command is applied at the next step (as before).
//   position_bias_rad: a fixed offset per joint added to the encoder reading (empty = none).
#include <random>
#include <vector>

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
  double command_delay_s = 0.0;      // transport delay of the joint commands, whole physics steps
  Eigen::VectorXd position_bias_rad; // encoder offset per joint (size nq) or empty
};

class SimulatedMotors final : public hw::MotorInterface {
 public:
  explicit SimulatedMotors(World& world, const MotorParams& params = {});

  int numJoints() const override { return n_; }
  void read(hw::JointState& state) override;
  void write(const hw::JointCommand& command) override;

  // Once per physics step, before World::step().
  void applyTorques();

  // The command the servo applies now (with a delay: the one written D physics steps ago).
  const hw::JointCommand& command() const { return command_; }
  int delaySteps() const { return delay_steps_; }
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
  // The transport delay: commands written but not yet applied, oldest at head_.
  struct Pending {
    long step = 0;  // the physics step at whose start it was written
    hw::JointCommand command;
  };
  int delay_steps_ = 0;
  std::vector<Pending> pending_;
  int head_ = 0, pending_count_ = 0;
  long step_ = 0;  // physics steps applied so far
  bool written_ = false;
};

}  // namespace walk::sim
