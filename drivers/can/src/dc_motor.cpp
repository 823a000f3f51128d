// DC motor + gearbox + friction + load (dc_motor.hpp).
#include "walk/can/dc_motor.hpp"

#include <algorithm>
#include <cmath>

namespace walk::can {

DcMotorGearbox::DcMotorGearbox(const MotorModelParams& p) : p_(p) {
  const double N = p.gear_ratio;
  J_ = N * N * p.rotor_inertia_kgm2 + p.load_inertia_kgm2;
  damping_ = p.viscous_Nms_per_rad + p.efficiency * p.kt_Nm_per_A * p.kt_Nm_per_A * N * N / p.resistance_ohm;
}

void DcMotorGearbox::reset(double q_rad, double q_dot_rad_s) {
  q_ = q_rad;
  q_dot_ = q_dot_rad_s;
  current_A_ = 0.0;
  tau_m_ = 0.0;
}

double DcMotorGearbox::voltageFor(double tau_Nm, double q_dot_rad_s) const {
  const double N = p_.gear_ratio;
  return tau_Nm * p_.resistance_ohm / (p_.efficiency * N * p_.kt_Nm_per_A) + p_.kt_Nm_per_A * N * q_dot_rad_s;
}

void DcMotorGearbox::step(double voltage_V, double tau_load_Nm, double dt_s) {
  const double N = p_.gear_ratio;
  const double V = std::clamp(voltage_V, -p_.supply_V, p_.supply_V);
  // Drive torque without the damping terms (those are implicit below).
  const double F = p_.efficiency * N * p_.kt_Nm_per_A * V / p_.resistance_ohm - tau_load_Nm;
  double w;
  if (q_dot_ == 0.0 && std::abs(F) <= p_.coulomb_Nm) {
    w = 0.0;  // static friction holds
  } else {
    const double s = q_dot_ != 0.0 ? (q_dot_ > 0 ? 1.0 : -1.0) : (F > 0 ? 1.0 : -1.0);
    w = (J_ * q_dot_ + dt_s * (F - p_.coulomb_Nm * s)) / (J_ + dt_s * damping_);
    if (q_dot_ != 0.0 && w * q_dot_ < 0.0) w = 0.0;  // friction stops the joint, it does not reverse it
    if (q_dot_ == 0.0 && w * s < 0.0) w = 0.0;
  }
  q_dot_ = w;
  q_ += dt_s * w;
  current_A_ = (V - p_.kt_Nm_per_A * N * w) / p_.resistance_ohm;
  tau_m_ = p_.efficiency * N * p_.kt_Nm_per_A * current_A_;
}

}  // namespace walk::can
