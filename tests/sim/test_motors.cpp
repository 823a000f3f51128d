// The simulated motors behind hw::MotorInterface: the servo law, the effort limit, the joint
// limits, encoder quantisation and the input checks. The robot hangs from a fixed pelvis.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "sim_test_helpers.hpp"

namespace walk::sim {
namespace {

struct HungRobot {
  explicit HungRobot(const Model& m, ServoMode mode = ServoMode::Implicit, const MotorParams& extra = {})
      : model(m), world(m, terrain::Terrain(), fixedBase()), motors(world, withMode(extra, mode)), command(m.nq()),
        state(m.nq()) {
    q0 = crouchedPosture(m);
    Pose X;
    X.p = Eigen::Vector3d(0, 0, 1.0);  // far above the ground
    world.setRobotState(q0, Eigen::VectorXd::Zero(m.nq()), X);
    const JointGains g = mode == ServoMode::Implicit ? servoGains(m) : explicitServoGains(world);
    command.q_target = q0;
    command.kp = g.kp;
    command.kd = g.kd;
  }
  static WorldParams fixedBase() {
    WorldParams p;
    p.fixed_base = true;
    return p;
  }
  static MotorParams withMode(MotorParams p, ServoMode mode) {
    p.mode = mode;
    return p;
  }
  void run(double duration_s) {
    motors.write(command);
    const int steps = static_cast<int>(std::lround(duration_s / world.dt()));
    for (int i = 0; i < steps; ++i) {
      motors.applyTorques();
      world.step();
    }
    motors.read(state);
  }
  const Model& model;
  World world;
  SimulatedMotors motors;
  hw::JointCommand command;
  hw::JointState state;
  Eigen::VectorXd q0;
};

class Servo : public ::testing::TestWithParam<ServoMode> {};

TEST(Servo, HoldsAHangingArmWithTheProportionalTorque) {
  const Model& model = test::robot("small");
  HungRobot r(model, ServoMode::Implicit);
  const int j = Model::qIndex(model.jointIndex("l_shoulder_roll"));
  r.command.q_target[j] = 1.2;  // arm lifted sideways: gravity loads the joint
  r.run(2.0);
  const double error = r.command.q_target[j] - r.state.q[j];
  EXPECT_LT(std::abs(r.state.q_dot[j]), 1e-3);
  EXPECT_LT(std::abs(error), 0.05);
  EXPECT_GT(std::abs(r.state.tau[j]), 0.01);  // it does carry the arm
  // At rest the servo torque is the proportional term (the damping term is zero).
  EXPECT_NEAR(r.state.tau[j], r.command.kp[j] * error, 1e-3 * std::abs(r.state.tau[j]) + 1e-6);
  EXPECT_EQ(r.state.fault[j], hw::kFaultNone);
}

TEST_P(Servo, TorqueSaturatesAtTheEffortLimit) {
  const Model& model = test::robot("small");
  HungRobot r(model, GetParam());
  const int j = Model::qIndex(model.jointIndex("l_elbow_pitch"));
  r.command.q_target[j] = r.q0[j] - 100.0;  // a huge error towards the lower limit
  const double effort = model.bodies[Model::bodyOfQ(j)].limits.effort_max_Nm;
  r.run(0.02);
  EXPECT_DOUBLE_EQ(r.state.tau[j], -effort);
  EXPECT_TRUE(r.state.fault[j] & hw::kFaultTorqueSaturated);
  r.command.q_target[j] = r.q0[j] + 100.0;
  r.run(0.02);
  EXPECT_DOUBLE_EQ(r.state.tau[j], effort);
}

TEST_P(Servo, JointLimitsHoldOneJointAtATime) {
  const Model& model = test::robot("small");
  for (const char* joint : {"l_elbow_pitch", "l_knee_pitch", "neck_yaw", "r_ankle_roll"}) {
    HungRobot r(model, GetParam());
    const int j = Model::qIndex(model.jointIndex(joint));
    const JointLimits& l = model.bodies[Model::bodyOfQ(j)].limits;
    for (double push : {+10.0, -10.0}) {
      r.command.q_target[j] = r.q0[j] + push;  // full (stall) torque past the limit
      r.run(0.5);
      // At 10 solver iterations a stop loaded with the full effort settles within 0.015 rad
      // (the knee: 13 mrad; 0.04 mrad at 50 iterations), the others within 0.1 mrad.
      EXPECT_LE(r.state.q[j], l.q_max_rad + 0.015) << joint;
      EXPECT_GE(r.state.q[j], l.q_min_rad - 0.015) << joint;
      EXPECT_TRUE(r.state.fault[j] & hw::kFaultAtPositionLimit) << joint;
      EXPECT_LT(std::abs(r.state.q_dot[j]), 1e-3) << joint;
    }
  }
}

TEST_P(Servo, JointLimitsHoldWithEveryJointPushing) {
  const Model& model = test::robot("small");
  HungRobot r(model, GetParam());
  // Every joint driven far past its upper limit at full torque, then past its lower limit: the
  // coupled limits still hold within 0.02 rad (1.1 deg) at 10 solver iterations.
  for (double push : {+10.0, -10.0}) {
    for (int j = 0; j < model.nq(); ++j) r.command.q_target[j] = r.q0[j] + push;
    r.run(1.0);
    for (int j = 0; j < model.nq(); ++j) {
      const JointLimits& l = model.bodies[Model::bodyOfQ(j)].limits;
      const std::string& name = model.bodies[Model::bodyOfQ(j)].joint_name;
      EXPECT_LE(r.state.q[j], l.q_max_rad + 0.02) << name;
      EXPECT_GE(r.state.q[j], l.q_min_rad - 0.02) << name;
      EXPECT_TRUE(r.state.fault[j] & hw::kFaultAtPositionLimit) << name << " q = " << r.state.q[j];
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Modes, Servo, ::testing::Values(ServoMode::Implicit, ServoMode::Explicit),
                         [](const auto& info) { return info.param == ServoMode::Implicit ? "implicit" : "explicit"; });

TEST(Servo, ImplicitServoKeepsTheAdultsFingersStable) {
  // 20 g finger links with kp = 10 N m/rad: an explicit servo at 1 kHz would diverge.
  const Model& model = test::robot("adult");
  HungRobot r(model);
  const int j = Model::qIndex(model.jointIndex("l_index_distal"));
  r.command.q_target[j] = 1.0;
  r.run(1.0);
  EXPECT_NEAR(r.state.q[j], 1.0, 0.02);
  EXPECT_LT(r.state.q_dot.cwiseAbs().maxCoeff(), 0.01);
}

TEST(Encoders, QuantiseAndAddNoise) {
  const Model& model = test::robot("small");
  MotorParams p;
  p.resolution_rad = 2.0 * M_PI / 4096.0;  // a 12-bit encoder
  HungRobot r(model, ServoMode::Implicit, p);
  r.run(0.1);
  for (int j = 0; j < model.nq(); ++j) {
    const double steps = r.state.q[j] / p.resolution_rad;
    EXPECT_NEAR(steps, std::round(steps), 1e-9);
    EXPECT_LE(std::abs(r.state.q[j] - r.world.jointPosition(j)), 0.5 * p.resolution_rad + 1e-12);
  }
  MotorParams noisy;
  noisy.position_noise_rad = 0.01;
  HungRobot n(model, ServoMode::Implicit, noisy);
  double sum_sq = 0.0;
  int count = 0;
  for (int k = 0; k < 200; ++k) {
    n.motors.read(n.state);
    for (int j = 0; j < model.nq(); ++j, ++count) sum_sq += std::pow(n.state.q[j] - n.world.jointPosition(j), 2);
  }
  EXPECT_NEAR(std::sqrt(sum_sq / count), 0.01, 0.001);
}

TEST(Motors, WriteAndReadCheckTheirInput) {
  const Model& model = test::robot("small");
  HungRobot r(model);
  hw::JointCommand short_command(model.nq() - 1);
  EXPECT_THROW(r.motors.write(short_command), std::invalid_argument);
  hw::JointCommand c = r.command;
  const int j = Model::qIndex(model.jointIndex("r_knee_pitch"));
  c.kp[j] = -1.0;
  try {
    r.motors.write(c);
    ADD_FAILURE() << "negative kp accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("r_knee_pitch"), std::string::npos) << e.what();
  }
  c = r.command;
  c.q_target[j] = std::nan("");
  EXPECT_THROW(r.motors.write(c), std::invalid_argument);
  hw::JointState wrong(3);
  EXPECT_THROW(r.motors.read(wrong), std::invalid_argument);
  EXPECT_EQ(r.motors.numJoints(), model.nq());
}


TEST(MotorDelay, ACommandIsAppliedExactlyTheDelayAfterItWasWritten) {
  const Model& model = test::robot("small");
  MotorParams p;
  p.command_delay_s = 0.007;  // 7 physics steps of 1 ms
  HungRobot r(model, ServoMode::Implicit, p);
  EXPECT_EQ(r.motors.delaySteps(), 7);
  hw::JointCommand c = r.command;
  r.motors.write(c);  // the first command: applied at once
  const int j = Model::qIndex(model.jointIndex("r_knee_pitch"));
  long step = 0;
  std::vector<double> applied;  // q_target of the knee the servo used at each step
  for (int cycle = 0; cycle < 6; ++cycle) {
    c.q_target[j] = r.q0[j] + 0.01 * (cycle + 1);  // written at step 5 (cycle + 1)
    for (int k = 0; k < 5; ++k, ++step) {
      r.motors.applyTorques();
      applied.push_back(r.motors.command().q_target[j]);
      r.world.step();
    }
    r.motors.write(c);
  }
  ASSERT_EQ(applied.size(), 30u);
  for (int k = 0; k < 30; ++k) {
    // The command written at step 5 m (m >= 1) applies from step 5 m + 7 on.
    const int newest_written = k >= 12 ? (k - 7) / 5 : 0;  // cycle index m of the newest aged command
    const double expected = newest_written == 0 ? r.q0[j] : r.q0[j] + 0.01 * newest_written;
    EXPECT_DOUBLE_EQ(applied[k], expected) << "step " << k;
  }
}

TEST(MotorDelay, ZeroDelayIsTheUndelayedServoAndBadDelaysAreRefused) {
  const Model& model = test::robot("small");
  HungRobot plain(model), zero(model, ServoMode::Implicit, MotorParams{});
  plain.command.q_target.array() += 0.05;
  zero.command.q_target.array() += 0.05;
  plain.run(0.05);
  zero.run(0.05);
  EXPECT_EQ(plain.state.q, zero.state.q);
  // Within the delay the servo still applies the command held before: the robot moves exactly as
  // one whose command did not change, and an undelayed one has moved on.
  MotorParams d;
  d.command_delay_s = 0.01;
  HungRobot late(model, ServoMode::Implicit, d), hold(model), early(model);
  late.motors.write(late.command);  // the first command: the posture held
  late.command.q_target.array() += 0.05;
  late.run(0.005);  // written now, applied after 10 ms
  hold.run(0.005);
  early.motors.write(early.command);
  early.command.q_target.array() += 0.05;
  early.run(0.005);
  EXPECT_EQ(late.state.q, hold.state.q);
  EXPECT_GT((early.state.q - hold.state.q).norm(), 1e-3);
  World& w = plain.world;
  MotorParams half;
  half.command_delay_s = 0.0025;  // not a whole number of 1 ms steps
  EXPECT_THROW(SimulatedMotors(w, half), std::invalid_argument);
  MotorParams negative;
  negative.command_delay_s = -0.001;
  EXPECT_THROW(SimulatedMotors(w, negative), std::invalid_argument);
}

TEST(Encoders, BiasOffsetsEveryJointByItsOwnValue) {
  const Model& model = test::robot("small");
  MotorParams p;
  p.position_bias_rad = Eigen::VectorXd::LinSpaced(model.nq(), -0.01, 0.01);
  HungRobot r(model, ServoMode::Implicit, p);
  r.run(0.02);
  for (int j = 0; j < model.nq(); ++j)
    EXPECT_NEAR(r.state.q[j] - r.world.jointPosition(j), p.position_bias_rad[j], 1e-15) << j;
  MotorParams wrong;
  wrong.position_bias_rad = Eigen::VectorXd::Zero(3);
  try {
    SimulatedMotors m(r.world, wrong);
    ADD_FAILURE() << "a bias of 3 entries accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("position_bias_rad"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace walk::sim
