#pragma once
// Hardware in the loop: the emulated motor nodes drive the joints of a Bullet world
// (walk::can::ExternalPlant). The nodes keep their PID at 5 kHz and their state machines; the
// mechanism is the simulated robot. Per physics step (1 kHz) each joint gets the torque of its
// DC motor + gearbox from the mean H-bridge voltage V of the node's ticks in that step:
//     motor torque at the joint  tau_m = eta N kt i,   i = (V - kt N q_dot+) / R
//     reflected rotor inertia    J_a = N^2 J_rotor   (the gearbox's share of the joint inertia)
//     viscous + Coulomb friction b_v q_dot+ + tau_c sat(q_dot / 0.01 rad/s)
// The back-EMF, viscous and rotor-inertia terms are evaluated at the end-of-step velocity q_dot+,
// through the joint's ServoConstraint row (servo_constraint.hpp): tau = C (v_ref - q_dot+) with
//     C = eta kt^2 N^2 / R + b_v + J_a / dt,   C v_ref = eta N kt V / R - tau_c sat(q_dot) + (J_a / dt) q_dot.
// Evaluated explicitly (World::addJointTorque with the start-of-step velocity) these terms alone
// are unstable at 1 kHz on the small robot's light links: J_a = 0.02 kg m^2 and the back-EMF
// damping 0.6 N m s/rad against link inertias of about 1e-4 kg m^2 (kd dt / I >> 2).
// The node's encoder reads the Bullet joint angle at the start of the current physics step
// (quantised by the node). After each step the armature current i and tau_m are computed from
// Bullet's new joint velocity. Each step is followed by Sensors::sample and FallDetector::check.
//
// Until setRunning(true) the physics is held (the robot on a stand while the drives come up):
// the nodes tick against the frozen joints.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "walk/can/can_config.hpp"
#include "walk/can/joint_plant.hpp"
#include "walk/sim/fall_detector.hpp"
#include "walk/sim/sensors.hpp"
#include "walk/sim/world.hpp"

namespace walk::can::test {

class BulletJointPlant final : public ExternalPlant {
 public:
  BulletJointPlant(sim::World& world, const CanConfig& config, sim::Sensors* sensors = nullptr, sim::FallDetector* fall = nullptr)
      : world_(world), sensors_(sensors), fall_(fall) {
    const int nq = world.model().nq();
    joints_.resize(static_cast<std::size_t>(nq));
    for (const BusConfig& b : config.buses)
      for (const JointCanConfig& j : b.joints) {
        if (j.q_index < 0 || j.q_index >= nq) throw std::out_of_range("BulletJointPlant: joint '" + j.joint + "' has q_index " + std::to_string(j.q_index));
        Joint& J = joints_[static_cast<std::size_t>(j.q_index)];
        J.present = true;
        J.p = j.motor;
        J.q = world.jointPosition(j.q_index);
        J.q_dot = world.jointVelocity(j.q_index);
      }
  }

  JointPlant& joint(int q_index) override {
    if (q_index < 0 || q_index >= static_cast<int>(joints_.size()) || !joints_[static_cast<std::size_t>(q_index)].present)
      throw std::out_of_range("BulletJointPlant: no motor on joint " + std::to_string(q_index));
    return joints_[static_cast<std::size_t>(q_index)];
  }
  double stepTime_s() const override { return world_.dt(); }

  void setRunning(bool running) {
    running_ = running;
    syncState();
  }
  bool running() const { return running_; }
  std::uint64_t steps() const { return steps_; }

  void step() override {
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

 private:
  struct Joint final : JointPlant {
    bool present = false;
    MotorModelParams p;
    double q = 0.0, q_dot = 0.0, V = 0.0, current_A = 0.0, tau_m = 0.0;
    double v_dt_sum = 0.0, t_sum = 0.0;
    double position() const override { return q; }
    double velocity() const override { return q_dot; }
    double current() const override { return current_A; }
    double jointTorque() const override { return tau_m; }
    void drive(double voltage_V, double dt_s) override {
      v_dt_sum += voltage_V * dt_s;
      t_sum += dt_s;
    }
  };

  void syncState() {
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

  sim::World& world_;
  sim::Sensors* sensors_;
  sim::FallDetector* fall_;
  std::vector<Joint> joints_;
  bool running_ = false;
  std::uint64_t steps_ = 0;
};

}  // namespace walk::can::test
