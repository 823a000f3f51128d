// At rest in DSP the measured ZMP must sit on the COG projection. With the committed state of
// the controller the adult hopped from foot to foot in the initial DSP (one foot unloaded in 94 %
// of the physics steps, measured ZMP 2-2.6 cm beside the COG): the foot force difference control
// assumed a leg stiffness of weight / (5 % leg length), ~10x below the adult's servo stiffness.
// The sensors and the ZMP formula are right (the robot held by its servos alone: < 1 mm).
#include <gtest/gtest.h>

#include <cstdio>

#include <Eigen/Geometry>
#include <Eigen/LU>

#include "control_test_helpers.hpp"
#include "walk/control/leg_stiffness.hpp"
#include "walk/sim/joint_gains.hpp"
#include "walk/sim/standing_pose.hpp"

namespace walk::control::test {
namespace {

const Model& robotNamed(const std::string& name) {
  return name == "small" ? walk::test::smallRobot() : walk::test::adultRobot();
}

struct RestStats {
  int steps = 0, unloaded_steps = 0;   // physics steps with a foot carrying no contact force
  double zmp_cog_mean_m = 0.0;         // mean |measured ZMP - COG| (x, y) over the last half
};

// The first 0.6 s of the flat walk (initial DSP, the ZMP reference still and the COG nearly so),
// the controller in the loop; hold_posture: the initial posture held by the servos alone.
RestStats standStill(const std::string& robot, const ControllerOptions& o, bool hold_posture) {
  WalkSetup setup;
  setup.plan_file = planPath(robot + "_flat_10.yaml");
  setup.sim_model = &robotNamed(robot);
  setup.options = o;
  WalkRig rig(setup);
  const Model& model = *setup.sim_model;
  RestStats st;
  int n = 0;
  for (int c = 0; c < 120; ++c) {
    rig.motors.read(rig.state);
    rig.controller.update(rig.state, rig.sensors->readings(), rig.command);
    if (hold_posture) {
      rig.command.q_target = rig.q0;
      rig.command.q_dot_target.setZero();
      rig.command.tau_ff.setZero();
    }
    rig.motors.write(rig.command);
    for (int k = 0; k < 5; ++k) {
      rig.motors.applyTorques();
      rig.world.step();
      rig.sensors->sample();
      rig.fall->check();
      ++st.steps;
      if (rig.world.bodyContact(model.legs[0].foot_body).force_W.z() <= 0.0 ||
          rig.world.bodyContact(model.legs[1].foot_body).force_W.z() <= 0.0)
        ++st.unloaded_steps;
    }
    if (c >= 60) {
      const sim::SensorReadings& r = rig.sensors->readings();
      EXPECT_TRUE(r.zmp.valid);
      st.zmp_cog_mean_m += (r.zmp.p_W - rig.world.cog_W()).head<2>().norm();
      ++n;
    }
  }
  EXPECT_FALSE(rig.fall->fallen());
  st.zmp_cog_mean_m /= n;
  return st;
}

class AtRest : public ::testing::TestWithParam<std::string> {};

TEST_P(AtRest, MeasuredZmpIsOnTheCogProjectionInDsp) {
  const std::string& robot = GetParam();
  const RestStats held = standStill(robot, {}, true);
  const RestStats ctrl = standStill(robot, {}, false);
  std::printf("%s at rest in DSP: servos only: |ZMP - COG| %.2f mm, unloaded steps %d/%d; controller: %.2f mm, %d/%d\n",
              robot.c_str(), held.zmp_cog_mean_m * 1e3, held.unloaded_steps, held.steps, ctrl.zmp_cog_mean_m * 1e3,
              ctrl.unloaded_steps, ctrl.steps);
  EXPECT_LT(held.zmp_cog_mean_m, 0.002);  // the sensors and the ZMP formula
  EXPECT_EQ(held.unloaded_steps, 0);
  EXPECT_LT(ctrl.zmp_cog_mean_m, 0.008);   // the COG itself starts to move in this window
  EXPECT_LE(ctrl.unloaded_steps, ctrl.steps / 100);
}

INSTANTIATE_TEST_SUITE_P(Robots, AtRest, ::testing::Values("small", "adult"));

// The cause: with the old plant gain K = weight / (0.05 leg length) the adult hops between its feet.
TEST(AtRestOldGain, TheOldForceDifferenceGainMakesTheAdultHop) {
  ControllerOptions o;
  o.force_difference_stiffness_N_m = 0.0;  // weight / (0.05 leg length)
  o.stabiliser_params.force_difference_time_s = 0.1;         // the committed T_f
  o.stabiliser_params.force_filter_cutoff_hz = 0.0;          // and no filter of its own (the 20 Hz filter alone stops the hopping)
  const RestStats st = standStill("adult", o, false);
  std::printf("adult, old force difference gain: |ZMP - COG| %.2f mm, unloaded steps %d/%d\n", st.zmp_cog_mean_m * 1e3,
              st.unloaded_steps, st.steps);
  EXPECT_GT(st.unloaded_steps, st.steps / 2);
  EXPECT_GT(st.zmp_cog_mean_m, 0.015);
}

// The leg's vertical servo stiffness (leg_stiffness.hpp) against K = J^-T diag(kp) J^-1 with the
// sole Jacobian taken by finite differences of the forward kinematics.
TEST(LegStiffness, MatchesAFiniteDifferenceJacobianAndScalesWithTheGains) {
  for (const char* robot : {"small", "adult"}) {
    const Model& model = robotNamed(robot);
    const Eigen::VectorXd q = sim::crouchedPosture(model);
    const Eigen::VectorXd kp = sim::servoGains(model).kp;
    const double k = legVerticalStiffness(model, q, kp, Side::Left);
    EXPECT_NEAR(k, legVerticalStiffness(model, q, kp, Side::Right), 1e-6 * k) << robot;
    EXPECT_NEAR(legVerticalStiffness(model, q, 2.0 * kp, Side::Left), 2.0 * k, 1e-6 * k) << robot;
    const Leg& leg = model.legs[0];
    KinematicsData kin(model);
    forwardKinematics(model, q, Pose::Identity(), kin);
    const Pose X0 = kin.X_WF[leg.sole_frame];
    Eigen::Matrix<double, 6, 6> J, Kq = Eigen::Matrix<double, 6, 6>::Zero();
    const double eps = 1e-6;
    for (int j = 0; j < 6; ++j) {
      const int qi = Model::qIndex(leg.body[j]);
      Eigen::VectorXd qp = q;
      qp(qi) += eps;
      forwardKinematics(model, qp, Pose::Identity(), kin);
      const Pose& X = kin.X_WF[leg.sole_frame];
      const Eigen::AngleAxisd aa(X.R * X0.R.transpose());
      J.col(j) << (X.p - X0.p) / eps, aa.axis() * aa.angle() / eps;
      Kq(j, j) = kp(qi);
    }
    const Eigen::Matrix<double, 6, 6> Jinv = J.inverse();
    const double k_fd = (Jinv.transpose() * Kq * Jinv)(2, 2);
    const double weight_based = model.total_mass_kg * 9.81 / (0.05 * gait::gaitLimitsFromModel(model).leg_length_m);
    std::printf("%s: leg vertical servo stiffness %.0f N/m (finite differences %.0f; weight / 5 %% leg length %.0f)\n",
                robot, k, k_fd, weight_based);
    EXPECT_NEAR(k, k_fd, 1e-3 * k) << robot;
    EXPECT_GT(k, 3.0 * weight_based) << robot;
  }
  const Model& small = robotNamed("small");
  EXPECT_THROW(legVerticalStiffness(small, Eigen::VectorXd::Zero(3), sim::servoGains(small).kp, Side::Left),
               std::invalid_argument);
  EXPECT_THROW(legVerticalStiffness(small, sim::crouchedPosture(small), Eigen::VectorXd::Zero(small.nq()), Side::Left),
               std::invalid_argument);
}

}  // namespace
}  // namespace walk::control::test
