#pragma once
// Hardware in the loop: a scenario walked in Bullet by the WalkingController through the `can`
// backend or the simulated motors (tests/can/test_walk_hil.cpp, tests/bench/bench_can.cpp).
// WalkingController -> CanMotors (RPDO1 position + velocity offset 0x60B1 + torque offset 0x60B2,
// SYNC, over the user-space bus) -> motor-node emulator (Fig. 7-4 nodes, PID at 5 kHz, cubic
// interpolation between set-points) -> BulletJointPlant (DC motor torque on the Bullet joints, 1 kHz
// physics, 5 PID ticks per step) -> TPDOs -> CanMotors::read() -> controller, in lockstep: one
// SYNC = 5 ms of physics. The rig is the scenario's own (scenarioWalk, scenarioControllerOptions,
// simulatedRobotParams, startPelvisPose: what ScenarioRun and the server's session use); only the
// motors differ, so the final footholds of the two can be compared.
#include <chrono>
#include <ctime>
#include <cmath>
#include <functional>
#include <memory>
#include <string>

#include "can_rig.hpp"
#include "walk/can/bullet_joint_plant.hpp"
#include "walk/control/planned_torques.hpp"
#include "walk/control/walking_controller.hpp"
#include "walk/scenario/scenario_run.hpp"

namespace walk::can::test {


enum class Motors { Sim, Can };

struct HilResult {
  bool started = false, fell = false, finished = false, controller_failed = false, safe_stopped = false;
  std::string fall_text, controller_error, alarm;
  double t_end_s = 0.0;
  int cycles = 0;
  std::array<double, 2> final_foot_error_m{};   // horizontal, sole vs the gait's final foothold
  std::array<Eigen::Vector2d, 2> final_sole_W;  // horizontal sole positions at the end
  Eigen::VectorXd joint_error_mean_rad;         // |encoder after the SYNC - set-point sent with it|
  std::vector<std::string> joint_names;
  double cog_est_vs_true_mean_m = 0, cog_est_vs_true_max_m = 0;  // horizontal, true = Bullet
  double zmp_error_mean_m = 0;
  // Per plan step (the cycles whose controller record carries that step, the initial and final DSP
  // included): what the two runs of a route are compared by, step by step.
  struct Step {
    int step = -1;
    int cycles = 0;
    double t_end_s = 0.0;
    std::array<Eigen::Vector2d, 2> sole_W{Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};  // at the step's end
    std::array<double, 2> sole_vs_plan_m{0.0, 0.0};  // horizontal, against the gait's soles at that sample
    double t_gait_s = 0.0;                          // the gait time of the step's last cycle
    double zmp_error_mean_m = 0.0;           // |measured - reference|, horizontal
    double zmp_measured_vs_desired_mean_m = 0.0;
    double cog_true_vs_planned_mean_m = 0.0;  // Bullet's COG against the gait's, horizontal
    double cog_est_vs_true_mean_m = 0.0;
    double ankle_correction_max_rad = 0.0;   // the stabiliser's foot damping, either foot
    double foot_height_correction_max_m = 0.0;
    double leg_joint_error_mean_rad = 0.0;   // |encoder - previous set-point|, mean over the leg joints
  };
  std::vector<Step> steps;
};

inline double processCpu_s() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

inline std::string scenarioPath(const std::string& name) { return std::string(WALK_SOURCE_DIR) + "/scenarios/" + name + ".yaml"; }

// The scenario walked by the WalkingController on the simulated robot, through `motors`.
// cycle_work (optional): called every walking cycle with the wall time of the motors' write() +
// read() (CAN: master, hub, emulated nodes and the 5 physics steps; sim: SimRunner's 5 steps).
// solver_iterations 0: with CAN the configuration's plant_solver_iterations (the stiff rotor rows;
// as the server's backend, physicsSolverIterations), the scenario's own with sim motors.

// cycle_work (optional): called every walking cycle with the wall time and the process CPU time
// (all threads: master, hub, emulator) of the motors' write() + read().
inline HilResult walkScenario(const std::string& scenario_name, Motors motors_kind,
                              const std::function<void(double wall_s, double cpu_s)>& cycle_work = {}, int solver_iterations = 0) {
  HilResult out;
  const scenario::Scenario sc = scenario::loadScenario(scenarioPath(scenario_name));
  const Model model = loadUrdf(robotUrdfPath(sc.robot));
  const int nq = model.nq();
  const gait::GaitLimits limits = scenario::scenarioGaitLimits(sc, model);
  const scenario::ScenarioWalk walk = scenario::scenarioWalk(sc, limits);
  const control::ControllerOptions options = scenario::scenarioControllerOptions(sc, std::nullopt, &walk.plan);
  const gait::GaitTrajectory& gait = walk.gait;
  const Eigen::VectorXd q0 = control::WalkingController::initialPosture(model, gait, options);
  const bool can = motors_kind == Motors::Can;
  CanConfig config;
  if (can) {
    config = loadCanConfig(configPath(sc.robot));
    resolveJoints(config, model);
  }
  // CAN: every joint carries its gearbox's reflected rotor inertia as a stiff row
  // (bullet_joint_plant.hpp), which needs more solver iterations than the default 10.
  const sim::SimulatedRobotParams params =
      scenario::simulatedRobotParams(sc, solver_iterations > 0 ? solver_iterations : (can ? config.plant_solver_iterations : 0));
  sim::SimulatedRobot robot(model, sc.terrain, params, q0, scenario::startPelvisPose(model, q0, gait));

  hw::JointState state(nq);
  hw::SensorReadings sensors;
  hw::JointCommand command(nq);
  control::WalkingController controller(model, options);
  command.q_target = q0;
  command.kp = controller.kp();
  command.kd = controller.kd();
  if (options.feedforward_torque) {  // standing: the start sample's torques (as the session)
    control::PlannedTorqueWorkspace ws(model);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(nq);
    control::plannedTorqueAt(model, limits, gait.samples.front(), q0, zero, zero, ws, command.tau_ff);
  }

  std::unique_ptr<BulletJointPlant> plant;
  std::unique_ptr<Rig> rig;
  std::unique_ptr<CanMotors> can_motors;
  if (can) {
    plant = std::make_unique<BulletJointPlant>(robot.world(), config, &robot.sensors(), &robot.fallDetector());
    rig = std::make_unique<Rig>(config, EmulatorOptions{}, plant.get());
    can_motors = rig->motors(nq);
    // The drives keep their own gains: the stabiliser's plant gains from them (as the server's session).
    controller.setServoStiffness(can_motors->ownServoStiffness());
    out.started = can_motors->start(400);
    if (!out.started) return out;
    // Drives up, robot held: 60 cycles (0.3 s) for the SDO traffic of the bring-up to end.
    for (int i = 0; i < 60; ++i) {
      can_motors->write(command);
      can_motors->read(state);
    }
    plant->setRunning(true);
  }
  out.started = true;
  auto read = [&] {
    if (can) {
      can_motors->read(state);  // the TPDOs after 5 ms of physics
      sensors = robot.sensors().readings();
    } else {
      robot.read(state, sensors);
    }
  };
  auto write = [&] {
    if (can) can_motors->write(command);
    else robot.write(command);
  };

  controller.start(gait, q0);
  Eigen::VectorXd err_sum = Eigen::VectorXd::Zero(nq);
  int err_n = 0, cog_n = 0, zmp_n = 0;
  double cog_t_sum = 0, zmp_sum = 0;
  Eigen::VectorXd q_target_prev = command.q_target;
  std::vector<int> leg_q;
  for (const Leg& leg : model.legs)
    for (int b : leg.body) leg_q.push_back(Model::qIndex(b));
  HilResult::Step cur;
  int cur_zmp_n = 0;
  auto soleXY = [&](int s) {
    const Leg& leg = model.legs[static_cast<std::size_t>(s)];
    return Eigen::Vector2d((robot.world().bodyPose(leg.foot_body) * model.frames[leg.sole_frame].X_BF).p.head<2>());
  };
  auto closeStep = [&] {
    if (cur.cycles == 0) return;
    const double n = cur.cycles;
    cur.cog_true_vs_planned_mean_m /= n;
    cur.cog_est_vs_true_mean_m /= n;
    cur.leg_joint_error_mean_rad /= n * static_cast<double>(leg_q.size());
    if (cur_zmp_n > 0) {
      cur.zmp_error_mean_m /= cur_zmp_n;
      cur.zmp_measured_vs_desired_mean_m /= cur_zmp_n;
    }
    cur.t_end_s = robot.time();
    const std::size_t k = std::min(gait.samples.size() - 1, static_cast<std::size_t>(std::lround(cur.t_gait_s / gait.dt_s)));
    for (int s = 0; s < 2; ++s) {
      cur.sole_W[static_cast<std::size_t>(s)] = soleXY(s);
      cur.sole_vs_plan_m[static_cast<std::size_t>(s)] = (soleXY(s) - gait.samples[k].sole(static_cast<Side>(s)).p.head<2>()).norm();
    }
    out.steps.push_back(cur);
  };
  const int settle = static_cast<int>(std::lround(sc.sim.settle_s / sc.sim.control_period_s));
  int after = 0;
  double write_s = 0.0, write_cpu_s = 0.0;
  write();
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    const double c0 = processCpu_s();
    read();
    if (cycle_work && controller.running())
      cycle_work(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() + write_s, processCpu_s() - c0 + write_cpu_s);
    ++out.cycles;
    if (robot.fallen() || (can && can_motors->safeStopped())) break;
    if (!controller.running() && after >= settle) break;
    // Table 7-4 form: the encoder after the SYNC against the set-point sent with it, while moving.
    if (controller.running() && (command.q_target - q_target_prev).cwiseAbs().maxCoeff() > 1e-9) {
      err_sum += (state.q - command.q_target).cwiseAbs();
      ++err_n;
    }
    q_target_prev = command.q_target;
    const Eigen::Vector3d p_WCogTrue = robot.world().cog_W();
    controller.update(state, sensors, command);
    if (controller.running()) {
      const control::CycleRecord& r = controller.lastRecord();
      if (r.step != cur.step || cur.cycles == 0) {
        closeStep();
        cur = HilResult::Step{};
        cur.step = r.step;
        cur_zmp_n = 0;
      }
      ++cur.cycles;
      cur.t_gait_s = r.t_s;
      cur.cog_true_vs_planned_mean_m += (p_WCogTrue - r.p_WCogPlanned).head<2>().norm();
      cur.cog_est_vs_true_mean_m += (r.p_WCogEstimated - p_WCogTrue).head<2>().norm();
      for (int s = 0; s < 2; ++s) {
        cur.ankle_correction_max_rad = std::max(cur.ankle_correction_max_rad, r.ankle_correction_rad[s].cwiseAbs().maxCoeff());
        cur.foot_height_correction_max_m = std::max(cur.foot_height_correction_max_m, std::abs(r.foot_height_correction_m[s]));
      }
      for (int qi : leg_q) cur.leg_joint_error_mean_rad += std::abs(state.q[qi] - q_target_prev[qi]);
      if (r.zmp_measured_valid) {
        cur.zmp_error_mean_m += (r.p_WZmpMeasured - r.p_WZmpRef).head<2>().norm();
        cur.zmp_measured_vs_desired_mean_m += (r.p_WZmpMeasured - r.p_WZmpDesired).head<2>().norm();
        ++cur_zmp_n;
      }
      const double et = (r.p_WCogEstimated - p_WCogTrue).head<2>().norm();
      cog_t_sum += et;
      out.cog_est_vs_true_max_m = std::max(out.cog_est_vs_true_max_m, et);
      ++cog_n;
      if (r.zmp_measured_valid) {
        zmp_sum += (r.p_WZmpMeasured - r.p_WZmpRef).head<2>().norm();
        ++zmp_n;
      }
    } else {
      ++after;
    }
    if (controller.failed()) break;
    const auto w0 = std::chrono::steady_clock::now();
    const double wc0 = processCpu_s();
    write();
    write_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - w0).count();
    write_cpu_s = processCpu_s() - wc0;
  }
  closeStep();
  out.t_end_s = robot.time();
  out.fell = robot.fallen();
  if (out.fell) {
    const sim::FallReport& f = *robot.fallDetector().report();
    out.fall_text = std::string(sim::reasonName(f.reason)) + " of " + f.link + " at t = " + std::to_string(f.t_s) + " s";
  }
  if (can) {
    out.safe_stopped = can_motors->safeStopped();
    out.alarm = can_motors->alarmText();
  }
  out.finished = controller.finished();
  out.controller_failed = controller.failed();
  out.controller_error = controller.error();
  out.joint_error_mean_rad = err_n > 0 ? Eigen::VectorXd(err_sum / err_n) : err_sum;
  for (int j = 0; j < nq; ++j) out.joint_names.push_back(model.bodies[Model::bodyOfQ(j)].joint_name);
  out.cog_est_vs_true_mean_m = cog_n ? cog_t_sum / cog_n : 0;
  out.zmp_error_mean_m = zmp_n ? zmp_sum / zmp_n : 0;
  const gait::GaitSample& last = gait.samples.back();
  for (int s = 0; s < 2; ++s) {
    const Leg& leg = model.legs[s];
    const Pose X_WS = robot.world().bodyPose(leg.foot_body) * model.frames[leg.sole_frame].X_BF;
    out.final_sole_W[s] = X_WS.p.head<2>();
    out.final_foot_error_m[s] = (X_WS.p - last.sole(static_cast<Side>(s)).p).head<2>().norm();
  }
  return out;
}

}  // namespace walk::can::test
