#pragma once
// A closed-loop walk in the Bullet world for the tests of tests/control/ (and the benchmark):
// plan -> gait (on the controller's model) -> initial posture -> robot placed on its soles ->
// WalkingController in the loop of SimRunner (5 physics steps of 1 ms per 5 ms cycle).
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "allocation_counter.hpp"
#include "robots.hpp"
#include "walk/control/walking_controller.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/sim/sim_runner.hpp"

namespace walk::control::test {

inline std::string planPath(const std::string& file) { return std::string(WALK_SOURCE_DIR) + "/scenarios/plans/" + file; }

// Every link mass (and its inertia, scaled alike) off by a uniform random factor in
// [1 - fraction, 1 + fraction], fixed seed.
inline Model perturbedMasses(const Model& model, double fraction, unsigned seed) {
  Model m = model;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(1.0 - fraction, 1.0 + fraction);
  for (Body& b : m.bodies) {
    const double f = u(rng);
    b.mass_kg *= f;
    b.I_Com_B *= f;
  }
  m.finalize();
  return m;
}

struct WalkResult {
  bool fell = false;
  std::string fall_text;
  bool controller_failed = false;
  std::string controller_error;
  bool finished = false;
  double t_end_s = 0.0;
  std::array<double, 2> final_foot_error_m{};      // horizontal sole position vs the final foothold
  double zmp_error_mean_m = 0.0;                   // mean |measured - reference| (x, y), valid samples
  double zmp_error_max_m = 0.0;
  int zmp_samples = 0;
  std::vector<double> joint_error_mean_rad;        // mean |q_measured - q_target| per joint (nq)
  std::vector<control::CycleRecord> records;
};

struct WalkSetup {
  std::string plan_file;
  const Model* sim_model = nullptr;
  const Model* controller_model = nullptr;    // defaults to sim_model
  ControllerOptions options;
  sim::SensorParams sensors{0.5, 0.02, 20.0};  // F/T noise 0.5 N, 0.02 N m, 20 Hz filter (docs/SIM.md)
  double settle_after_s = 0.5;                 // holding the final posture after the gait
  bool keep_records = false;
};

// Everything a walk needs, built outside the timed part of a benchmark.
struct WalkRig {
  explicit WalkRig(const WalkSetup& setup)
      : setup_(setup),
        sim_model(*setup.sim_model),
        ctrl_model(setup.controller_model ? *setup.controller_model : *setup.sim_model),
        plan(gait::loadFootstepPlan(setup.plan_file)),
        gait(gait::GaitGenerator(gait::gaitLimitsFromModel(ctrl_model)).generate(plan)),
        q0(WalkingController::initialPosture(ctrl_model, gait, setup.options)),
        world(sim_model, plan.terrain),
        motors(world),
        state(sim_model.nq()),
        command(sim_model.nq()),
        controller(ctrl_model, setup.options) {
    const gait::GaitSample& s0 = gait.samples.front();
    KinematicsData kin(sim_model);
    forwardKinematicsFixedFoot(sim_model, q0, s0.stance, s0.sole(s0.stance), kin);
    const Pose X_WP = kin.X_WB[0];
    world.setRobotState(q0, Eigen::VectorXd::Zero(sim_model.nq()), X_WP);
    const double pelvis_h = X_WP.p.z() - s0.sole(s0.stance).p.z();
    sensors = std::make_unique<sim::Sensors>(world, setup.sensors);
    fall = std::make_unique<sim::FallDetector>(world, pelvis_h);
    runner = std::make_unique<sim::SimRunner>(world, motors, *sensors, fall.get());
    controller.start(gait, q0);
    command.q_target = q0;
    command.kp = controller.kp();
    command.kd = controller.kd();
    motors.write(command);
  }

  // One control cycle: read, update, write, 5 ms of physics.
  void cycle() {
    motors.read(state);
    controller.update(state, sensors->readings(), command);
    motors.write(command);
    runner->runCycle();
  }

  WalkResult run() {
    WalkResult out;
    const int nq = sim_model.nq();
    std::vector<double> err_sum(nq, 0.0);
    int err_n = 0;
    double zmp_sum = 0.0;
    const int settle = static_cast<int>(std::lround(setup_.settle_after_s / runner->controlPeriod_s()));
    int after = 0;
    Eigen::VectorXd q_target_prev = q0;
    for (;;) {
      if (!controller.running() && after >= settle) break;
      motors.read(state);
      if (controller.running()) {
        for (int j = 0; j < nq; ++j) err_sum[j] += std::abs(state.q(j) - q_target_prev(j));
        ++err_n;
      }
      controller.update(state, sensors->readings(), command);
      q_target_prev = command.q_target;
      motors.write(command);
      runner->runCycle();
      if (!controller.running()) ++after;
      const CycleRecord& r = controller.lastRecord();
      if (controller.running() && r.zmp_measured_valid) {
        const double e = (r.p_WZmpMeasured - r.p_WZmpRef).head<2>().norm();
        zmp_sum += e;
        out.zmp_error_max_m = std::max(out.zmp_error_max_m, e);
        ++out.zmp_samples;
      }
      if (setup_.keep_records) out.records.push_back(r);
      if (fall->fallen()) break;
      if (controller.failed()) break;
    }
    out.t_end_s = world.time();
    out.fell = fall->fallen();
    if (out.fell) {
      const sim::FallReport& f = *fall->report();
      out.fall_text = std::string(sim::reasonName(f.reason)) + " of " + f.link + " at t = " + std::to_string(f.t_s) + " s";
    }
    out.controller_failed = controller.failed();
    out.controller_error = controller.error();
    out.finished = controller.finished();
    out.zmp_error_mean_m = out.zmp_samples > 0 ? zmp_sum / out.zmp_samples : 0.0;
    out.joint_error_mean_rad.resize(nq);
    for (int j = 0; j < nq; ++j) out.joint_error_mean_rad[j] = err_n > 0 ? err_sum[j] / err_n : 0.0;
    const gait::GaitSample& last = gait.samples.back();
    for (int s = 0; s < 2; ++s) {
      const Leg& leg = sim_model.legs[s];
      const Pose X_WS = world.bodyPose(leg.foot_body) * sim_model.frames[leg.sole_frame].X_BF;
      out.final_foot_error_m[s] = (X_WS.p - last.sole(static_cast<Side>(s)).p).head<2>().norm();
    }
    return out;
  }

  WalkSetup setup_;
  const Model& sim_model;
  const Model& ctrl_model;
  gait::FootstepPlan plan;
  gait::GaitTrajectory gait;
  Eigen::VectorXd q0;
  sim::World world;
  sim::SimulatedMotors motors;
  hw::JointState state;
  hw::JointCommand command;
  std::unique_ptr<sim::Sensors> sensors;
  std::unique_ptr<sim::FallDetector> fall;
  std::unique_ptr<sim::SimRunner> runner;
  WalkingController controller;
};

inline WalkResult runWalk(const WalkSetup& setup) { return WalkRig(setup).run(); }

}  // namespace walk::control::test
