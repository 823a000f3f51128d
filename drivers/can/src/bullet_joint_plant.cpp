// The emulated motor nodes drive a Bullet world (bullet_joint_plant.hpp).
#include "walk/can/bullet_joint_plant.hpp"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace walk::can {

BulletJointPlant::BulletJointPlant(sim::World& world, const CanConfig& config, sim::Sensors* sensors, sim::FallDetector* fall)
    : world_(world), sensors_(sensors), fall_(fall) {
  const int nq = world.model().nq();
  joints_.resize(static_cast<std::size_t>(nq));
  for (const BusConfig& b : config.buses)
    for (const JointCanConfig& j : b.joints) {
      if (j.q_index < 0 || j.q_index >= nq)
        throw std::out_of_range("BulletJointPlant: joint '" + j.joint + "' of bus '" + b.name + "' has q_index " + std::to_string(j.q_index) +
                                " outside 0.." + std::to_string(nq - 1));
      Joint& J = joints_[static_cast<std::size_t>(j.q_index)];
      J.present = true;
      J.p = j.motor;
      J.q = world.jointPosition(j.q_index);
      J.q_dot = world.jointVelocity(j.q_index);
    }
}

JointPlant& BulletJointPlant::joint(int q_index) {
  if (q_index < 0 || q_index >= static_cast<int>(joints_.size()) || !joints_[static_cast<std::size_t>(q_index)].present)
    throw std::out_of_range("BulletJointPlant: no motor on joint " + std::to_string(q_index));
  return joints_[static_cast<std::size_t>(q_index)];
}

void BulletJointPlant::setRunning(bool running) {
  running_ = running;
  syncState();
}

void BulletJointPlant::step() {
  const double dt = world_.dt();
  for (std::size_t q = 0; q < joints_.size(); ++q) {
    Joint& j = joints_[q];
    if (!j.present) continue;
    j.V = j.t_sum > 0 ? std::clamp(j.v_dt_sum / j.t_sum, -j.p.supply_V, j.p.supply_V) : 0.0;
    j.v_dt_sum = j.t_sum = 0.0;
    if (!running_) continue;
    const double N = j.p.gear_ratio, kt = j.p.kt_Nm_per_A, R = j.p.resistance_ohm, eta = j.p.efficiency;
    const double Ja = N * N * j.p.rotor_inertia_kgm2 + j.p.load_inertia_kgm2;
    const double C = eta * kt * kt * N * N / R + j.p.viscous_Nms_per_rad + Ja / dt;
    const double coulomb = j.p.coulomb_Nm * std::clamp(j.q_dot / 0.01, -1.0, 1.0);
    const double v_ref = (eta * N * kt * j.V / R - coulomb + Ja / dt * j.q_dot) / C;
    // The bound only guards against a solver blow-up: 100 x the stall torque.
    world_.servo(static_cast<int>(q)).setTarget(v_ref, C, 100.0 * j.p.ratedTorqueNm());
  }
  if (!running_) return;
  world_.step();
  ++steps_;
  if (sensors_) sensors_->sample();
  if (fall_) fall_->check();
  syncState();
}

void BulletJointPlant::syncState() {
  for (std::size_t q = 0; q < joints_.size(); ++q) {
    Joint& j = joints_[q];
    if (!j.present) continue;
    j.q = world_.jointPosition(static_cast<int>(q));
    j.q_dot = world_.jointVelocity(static_cast<int>(q));
    const double N = j.p.gear_ratio, kt = j.p.kt_Nm_per_A;
    j.current_A = running_ ? (j.V - kt * N * j.q_dot) / j.p.resistance_ohm : 0.0;
    j.tau_m = j.p.efficiency * N * kt * j.current_A;
  }
}

}  // namespace walk::can
