#pragma once
// Hardware in the loop: the emulated motor nodes drive the joints of a Bullet world
// (walk::can::ExternalPlant). The nodes keep their PID at 5 kHz and their state machines (Fig. 7-4);
// the mechanism is the simulated robot. Per physics step (1 kHz) each joint gets the torque of its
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
// Bullet's new joint velocity. Each step is followed by Sensors::sample and FallDetector::check
// (what sim::SimRunner does for the simulated backend).
//
// Until setRunning(true) the physics is held (the robot on a stand while the drives come up):
// the nodes tick against the frozen joints.
//
// Threads: step() runs on the emulator's thread; in lockstep the world is untouched between the
// TPDO1s of one SYNC and the next SYNC, so the control thread may read it then.
#include <cstdint>
#include <vector>

#include "walk/can/can_config.hpp"
#include "walk/can/joint_plant.hpp"
#include "walk/sim/fall_detector.hpp"
#include "walk/sim/sensors.hpp"
#include "walk/sim/world.hpp"

namespace walk::can {

class BulletJointPlant final : public ExternalPlant {
 public:
  // Every joint of `config` (resolved: q_index set) must be a joint of the world's model; throws
  // std::out_of_range naming the joint otherwise. sensors / fall may be null.
  BulletJointPlant(sim::World& world, const CanConfig& config, sim::Sensors* sensors = nullptr, sim::FallDetector* fall = nullptr);

  JointPlant& joint(int q_index) override;
  double stepTime_s() const override { return world_.dt(); }
  void step() override;

  void setRunning(bool running);
  bool running() const { return running_; }
  std::uint64_t steps() const { return steps_; }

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
  void syncState();

  sim::World& world_;
  sim::Sensors* sensors_;
  sim::FallDetector* fall_;
  std::vector<Joint> joints_;
  bool running_ = false;
  std::uint64_t steps_ = 0;
};

}  // namespace walk::can
