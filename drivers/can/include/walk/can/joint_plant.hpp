#pragma once
// The mechanism a motor node drives (its "plant"): either the node's own DC motor + gearbox model
// (dc_motor.hpp, the default) or an external one - a joint of a physics simulation, for
// hardware-in-the-loop runs where the node keeps its PID and state machines and the robot's body
// is simulated elsewhere (tests/can/bullet_joint_plant.hpp: a Bullet world).
//
// Per PID tick the node reads position() through its encoder, computes the H-bridge voltage and
// calls drive(voltage, dt); current() and jointTorque() are the motor's armature current and its
// torque at the joint (eta N kt i) after the last tick or physics step.
namespace walk::can {

class JointPlant {
 public:
  virtual ~JointPlant() = default;
  virtual double position() const = 0;     // joint angle [rad]
  virtual double velocity() const = 0;     // [rad/s]
  virtual double current() const = 0;      // armature current [A]
  virtual double jointTorque() const = 0;  // motor torque at the joint [N m]
  // One PID tick of dt_s with the H-bridge at voltage_V.
  virtual void drive(double voltage_V, double dt_s) = 0;
};

// A whole set of external joint plants advanced together (a physics world): the emulator runs
// round(pid_rate_hz * stepTime_s()) PID ticks of every node, then step(), until a control period
// has passed.
class ExternalPlant {
 public:
  virtual ~ExternalPlant() = default;
  // The plant of joint q_index (model configuration order); throws std::out_of_range when absent.
  virtual JointPlant& joint(int q_index) = 0;
  virtual double stepTime_s() const = 0;
  // One physics step with the voltages the nodes applied in the ticks since the last step.
  virtual void step() = 0;
};

}  // namespace walk::can
