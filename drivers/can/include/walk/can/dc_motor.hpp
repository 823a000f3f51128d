#pragma once
// A DC motor with a gearbox driving one joint (the plant of a motor node, section 7.2.2: the
// C30 controller drives its motor through an H-bridge with PID at 5 kHz). Joint-side quantities:
//   armature current (inductance neglected: L/R is far below the 200 us PID period)
//       i = (V - kt N q_dot) / R
//   joint torque of the motor   tau_m = eta N kt i
//   J q_ddot = tau_m - b q_dot - tau_c sgn(q_dot) - tau_load,   J = N^2 J_rotor + J_load
// with static friction: a joint at rest stays at rest while |tau_m - tau_load| <= tau_c.
// The damping terms (viscous and back-EMF) are integrated implicitly, so any step is stable.
#include "walk/can/can_config.hpp"

namespace walk::can {

class DcMotorGearbox {
 public:
  explicit DcMotorGearbox(const MotorModelParams& p);
  void reset(double q_rad, double q_dot_rad_s = 0.0);
  // Advances dt_s with terminal voltage V (clipped to +-supply) and the load torque at the joint.
  void step(double voltage_V, double tau_load_Nm, double dt_s);
  // Holds the mechanism (a jammed joint): velocity zero, position kept.
  void block() { q_dot_ = 0.0; }

  double q() const { return q_; }
  double qDot() const { return q_dot_; }
  double current() const { return current_A_; }
  double jointTorque() const { return tau_m_; }   // motor torque at the joint (after the gearbox)
  double inertia() const { return J_; }
  const MotorModelParams& params() const { return p_; }
  // Voltage that makes the motor give joint torque tau at joint speed q_dot (the PID's output stage).
  double voltageFor(double tau_Nm, double q_dot_rad_s) const;

 private:
  MotorModelParams p_;
  double J_, damping_;
  double q_ = 0.0, q_dot_ = 0.0, current_A_ = 0.0, tau_m_ = 0.0;
};

}  // namespace walk::can
