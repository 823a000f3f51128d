// Hardware in the loop: the small robot walks small_flat_10 in Bullet with the `can` backend.
// WalkingController -> CanMotors (RPDOs + SYNC over the user-space bus, 3 buses) -> motor-node
// emulator (Fig. 7-4 nodes, PID at 5 kHz) -> BulletJointPlant (walk/can/bullet_joint_plant.hpp: DC motor torque on the Bullet
// joints, 1 kHz physics, 5 PID ticks per step) -> TPDOs -> CanMotors::read() -> controller, in
// lockstep: one SYNC = 5 ms of physics. The controller's COG estimate (Fig. 7-13) comes from these
// encoders and the simulated IMU.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>

#include <gtest/gtest.h>

#include "can_rig.hpp"
#include "walk/can/bullet_joint_plant.hpp"
#include "walk/control/walking_controller.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/kinematics/forward_kinematics.hpp"

namespace walk::can {
namespace {

struct HilResult {
  bool started = false, fell = false, finished = false, controller_failed = false, safe_stopped = false;
  std::string fall_text, controller_error, alarm;
  double t_end_s = 0.0;
  int cycles = 0;
  std::array<double, 2> final_foot_error_m{};
  Eigen::VectorXd joint_error_mean_rad;
  double cog_est_vs_planned_mean_m = 0, cog_est_vs_planned_max_m = 0;  // horizontal
  double cog_est_vs_true_mean_m = 0, cog_est_vs_true_max_m = 0;        // horizontal, true = Bullet
  double zmp_error_mean_m = 0;
};

HilResult walkSmallFlatOnCan(double ki_Nm_per_rad_s) {
  HilResult out;
  const Model& model = test::smallModel();
  // The controller sets each node's kp and kd (SDO 0x2100) to its own servo gains (legs 25 N m/rad,
  // 1.25 N m s/rad); the configuration's integral gain 3000 N m/(rad s) was chosen for kp = 300 and
  // with these gains makes the loop J_a s^3 + kd s^2 + kp s + ki unstable (kd kp < J_a ki,
  // J_a = 0.02 kg m^2: the l_elbow_pitch node tripped on following error after 0.27 s). PD +
  // the controller's feed-forward torque, as the simulated backend.
  CanConfig config = test::smallConfig();
  for (BusConfig& b : config.buses)
    for (JointCanConfig& j : b.joints) j.gains.ki = ki_Nm_per_rad_s;
  const int nq = model.nq();
  const control::ControllerOptions options;
  const gait::FootstepPlan plan = gait::loadFootstepPlan(std::string(WALK_SOURCE_DIR) + "/scenarios/plans/small_flat_10.yaml");
  const gait::GaitTrajectory gait = gait::GaitGenerator(gait::gaitLimitsFromModel(model)).generate(plan);
  const Eigen::VectorXd q0 = control::WalkingController::initialPosture(model, gait, options);

  // Every joint carries its gearbox's reflected rotor inertia (0.02 kg m^2) as a stiff row
  // (walk/can/bullet_joint_plant.hpp); with the default 10 solver iterations these coupled rows do not
  // converge (the stance ankle got 0.1 N m of the 5 N m its motor gave, the robot sank and the
  // l_ankle_pitch node tripped on following error after 0.4 s); 100 iterations converge.
  sim::WorldParams world_params;
  world_params.solver_iterations = 100;
  sim::World world(model, plan.terrain, world_params);
  const gait::GaitSample& s0 = gait.samples.front();
  KinematicsData kin(model);
  forwardKinematicsFixedFoot(model, q0, s0.stance, s0.sole(s0.stance), kin);
  const Pose X_WP = kin.X_WB[0];
  world.setRobotState(q0, Eigen::VectorXd::Zero(nq), X_WP);
  sim::Sensors sensors(world, sim::SensorParams{0.5, 0.02, 20.0});
  sim::FallDetector fall(world, X_WP.p.z() - s0.sole(s0.stance).p.z());
  BulletJointPlant plant(world, config, &sensors, &fall);

  test::Rig rig(config, EmulatorOptions{}, &plant);
  auto motors = rig.motors(nq);
  out.started = motors->start(400);
  if (!out.started) return out;

  control::WalkingController controller(model, options);
  controller.start(gait, q0);
  hw::JointState state(nq);
  hw::JointCommand command(nq);
  command.q_target = q0;
  command.kp = controller.kp();
  command.kd = controller.kd();
  // Drives up, robot held: 60 cycles (0.3 s) so that the controller's gains reach every node (SDO,
  // one request in flight per bus).
  for (int i = 0; i < 60; ++i) {
    motors->write(command);
    motors->read(state);
  }
  plant.setRunning(true);

  Eigen::VectorXd err_sum = Eigen::VectorXd::Zero(nq);
  int err_n = 0, cog_n = 0, zmp_n = 0;
  double cog_p_sum = 0, cog_t_sum = 0, zmp_sum = 0;
  Eigen::VectorXd q_target_prev = q0;
  const int settle = 100;  // 0.5 s holding after the gait
  int after = 0;
  motors->write(command);
  for (;;) {
    motors->read(state);  // the TPDOs after 5 ms of physics
    ++out.cycles;
    if (fall.fallen() || motors->safeStopped()) break;
    if (!controller.running() && after >= settle) break;
    if (controller.running()) {
      err_sum += (state.q - q_target_prev).cwiseAbs();
      ++err_n;
    }
    const Eigen::Vector3d p_WCogTrue = world.cog_W();
    controller.update(state, sensors.readings(), command);
    q_target_prev = command.q_target;
    if (controller.running()) {
      const control::CycleRecord& r = controller.lastRecord();
      const double ep = (r.p_WCogEstimated - r.p_WCogPlanned).head<2>().norm();
      const double et = (r.p_WCogEstimated - p_WCogTrue).head<2>().norm();
      cog_p_sum += ep;
      cog_t_sum += et;
      out.cog_est_vs_planned_max_m = std::max(out.cog_est_vs_planned_max_m, ep);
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
    motors->write(command);
  }
  out.t_end_s = world.time();
  out.fell = fall.fallen();
  if (out.fell) {
    const sim::FallReport& f = *fall.report();
    out.fall_text = std::string(sim::reasonName(f.reason)) + " of " + f.link + " at t = " + std::to_string(f.t_s) + " s";
  }
  out.safe_stopped = motors->safeStopped();
  out.alarm = motors->alarmText();
  out.finished = controller.finished();
  out.controller_failed = controller.failed();
  out.controller_error = controller.error();
  out.joint_error_mean_rad = err_n > 0 ? Eigen::VectorXd(err_sum / err_n) : err_sum;
  out.cog_est_vs_planned_mean_m = cog_n ? cog_p_sum / cog_n : 0;
  out.cog_est_vs_true_mean_m = cog_n ? cog_t_sum / cog_n : 0;
  out.zmp_error_mean_m = zmp_n ? zmp_sum / zmp_n : 0;
  const gait::GaitSample& last = gait.samples.back();
  for (int s = 0; s < 2; ++s) {
    const Leg& leg = model.legs[s];
    const Pose X_WS = world.bodyPose(leg.foot_body) * model.frames[leg.sole_frame].X_BF;
    out.final_foot_error_m[s] = (X_WS.p - last.sole(static_cast<Side>(s)).p).head<2>().norm();
  }
  return out;
}

TEST(CanWalk, SmallRobotWalksFlatInBulletThroughTheCanBackend) {
  const HilResult r = walkSmallFlatOnCan(0.0);
  ASSERT_TRUE(r.started) << "the drives did not come up";
  const Model& model = test::smallModel();
  std::printf("can backend in the loop, small_flat_10: %d cycles, t_end %.3f s, fell %d (%s), finished %d, controller failed %d (%s), safe stop %d (%s)\n",
              r.cycles, r.t_end_s, r.fell, r.fall_text.c_str(), r.finished, r.controller_failed, r.controller_error.c_str(), r.safe_stopped,
              r.alarm.c_str());
  std::printf("sole error vs final foothold: L %.1f mm, R %.1f mm; mean |ZMP measured - ref| %.2f mm\n", 1e3 * r.final_foot_error_m[0],
              1e3 * r.final_foot_error_m[1], 1e3 * r.zmp_error_mean_m);
  std::printf("COG estimated from the encoders (Fig. 7-13), horizontal: vs planned mean %.2f / max %.2f mm; vs Bullet's true COG mean %.2f / max %.2f mm\n",
              1e3 * r.cog_est_vs_planned_mean_m, 1e3 * r.cog_est_vs_planned_max_m, 1e3 * r.cog_est_vs_true_mean_m, 1e3 * r.cog_est_vs_true_max_m);
  std::printf("mean |q_encoder - q_target| per joint [deg]:\n");
  for (int j = 0; j < model.nq(); ++j)
    std::printf("  %-18s %.3f\n", model.bodies[Model::bodyOfQ(j)].joint_name.c_str(), r.joint_error_mean_rad[j] * 180.0 / M_PI);
  EXPECT_FALSE(r.fell) << r.fall_text;
  EXPECT_FALSE(r.safe_stopped) << r.alarm;
  EXPECT_FALSE(r.controller_failed) << r.controller_error;
  EXPECT_TRUE(r.finished);
  EXPECT_LT(r.final_foot_error_m[0], 0.05);
  EXPECT_LT(r.final_foot_error_m[1], 0.05);
  EXPECT_LT(r.cog_est_vs_true_max_m, 0.02);
}

}  // namespace
}  // namespace walk::can
