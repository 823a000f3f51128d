// CanMotors against the in-process emulator over the user-space bus: bring-up, hold, faults
// (heartbeat loss, silence, EMCY) with safe stop and recovery, gains by SDO, candump log.
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "can_rig.hpp"
#include "walk/can/candump_log.hpp"
#include "walk/can/sdo.hpp"

namespace walk::can {
namespace {

using test::Rig;

hw::JointCommand holdCommand(const CanConfig& c, const hw::JointState& s) {
  hw::JointCommand cmd(s.size());
  cmd.q_target = s.q;
  for (const BusConfig& b : c.buses)
    for (const JointCanConfig& j : b.joints) {
      cmd.kp[j.q_index] = j.gains.kp;
      cmd.kd[j.q_index] = j.gains.kd;
    }
  return cmd;
}

int jointIndex(const CanConfig& c, const std::string& name) {
  for (const BusConfig& b : c.buses)
    for (const JointCanConfig& j : b.joints)
      if (j.joint == name) return j.q_index;
  return -1;
}

class CanMotorsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    config = test::smallConfig();
    config.command_gains = true;  // GainsGoToTheNodeBySdo: the command's kp, kd go to the nodes
    rig = std::make_unique<Rig>(config);
    // Start inside the joint limits (a target beyond a software limit is clipped there, and the
    // node would report a following error).
    const Model& m = test::smallModel();
    for (int q = 0; q < 24; ++q) {
      const JointLimits& l = m.bodies[static_cast<std::size_t>(Model::bodyOfQ(q))].limits;
      rig->emulator().setMechanismPosition(q, 0.3 * l.q_min_rad + 0.7 * l.q_max_rad);
    }
    motors = rig->motors(24);
    const bool ready = motors->start(400);
    if (!ready)
      for (int b = 0; b < motors->numBuses(); ++b)
        for (int k = 0; k < motors->master(b).numNodes(); ++k) {
          const MasterNode& n = motors->master(b).node(k);
          std::printf("bus %d node %d: %s, drive %s, sdo left %d, status %d, position %d\n", b, n.cfg.node, nodePhaseName(n.phase), canopen::driveStateName(n.drive),
                      n.sdo_count, n.have_status, n.have_position);
        }
    if (!ready)
      for (int b = 0; b < 3; ++b) {
        const HubStats h = rig->hubStats(b);
        const NodeSnapshot s = rig->emulator().snapshot(config.buses[static_cast<std::size_t>(b)].joints[0].q_index);
        std::printf("hub %d: %llu frames, %llu dropped, %d clients; node 1: t %.3f s, nmt %d, syncs %llu, sdo %llu; master tx %llu rx %llu timeouts %llu\n", b,
                    static_cast<unsigned long long>(h.frames), static_cast<unsigned long long>(h.dropped), h.clients, s.t_s, static_cast<int>(s.nmt),
                    static_cast<unsigned long long>(s.counters.syncs), static_cast<unsigned long long>(s.counters.sdo_requests),
                    static_cast<unsigned long long>(motors->master(b).stats().tx_frames), static_cast<unsigned long long>(motors->master(b).stats().rx_frames),
                    static_cast<unsigned long long>(motors->master(b).stats().lockstep_timeouts));
      }
    ASSERT_TRUE(ready) << "bring-up did not finish";
    state = hw::JointState(24);
    motors->read(state);
  }
  void cycle(const hw::JointCommand& cmd) {
    motors->write(cmd);
    motors->read(state);
  }
  CanConfig config;
  std::unique_ptr<Rig> rig;
  std::unique_ptr<CanMotors> motors;
  hw::JointState state;
};

TEST_F(CanMotorsTest, BringsUpAllNodesAndHoldsTheirPositions) {
  for (int q = 0; q < 24; ++q) {
    const NodeSnapshot s = rig->emulator().snapshot(q);
    EXPECT_EQ(s.drive, canopen::DriveState::OperationEnabled) << "joint " << q;
    EXPECT_EQ(s.primary, PrimaryState::PidControl) << "joint " << q;
    EXPECT_EQ(state.fault[static_cast<std::size_t>(q)], hw::kFaultNone) << "joint " << q;
    EXPECT_NEAR(state.q[q], s.q_true_rad, 1e-4) << "joint " << q;
  }
  const hw::JointCommand hold = holdCommand(config, state);
  const Eigen::VectorXd q_start = state.q;
  for (int i = 0; i < 40; ++i) cycle(hold);
  EXPECT_LT((state.q - q_start).cwiseAbs().maxCoeff(), 1e-3);
  EXPECT_FALSE(motors->safeStopped());
}

TEST_F(CanMotorsTest, LostNodeRaisesAlarmWithinThreeHeartbeatsSafeStopsAndRecovers) {
  const int knee = jointIndex(config, "l_knee_pitch");
  hw::JointCommand cmd = holdCommand(config, state);
  const double hb = config.heartbeat_period_s;
  for (int i = 0; i < 10; ++i) cycle(cmd);
  const double t_lost = state.t_s;
  rig->emulator().injectFault(knee, NodeFault::LostNode);
  // Keep commanding a motion of another joint: the safe stop must hold it.
  const int hip = jointIndex(config, "r_hip_pitch");
  int cycles = 0;
  while (!motors->safeStopped() && cycles < 200) {
    cmd.q_target[hip] += 0.002;
    cycle(cmd);
    ++cycles;
  }
  ASSERT_TRUE(motors->safeStopped());
  const double detect_s = motors->alarmTime_s() - t_lost;
  const MasterNode& n = motors->master(0).node(3);
  std::printf("lost node: alarm %.3f s after the fault, %.3f s after its last heartbeat (heartbeat period %.3f s): %s\n", detect_s,
              motors->alarmTime_s() - n.last_heartbeat_s, hb, motors->alarmText().c_str());
  EXPECT_LE(motors->alarmTime_s() - n.last_heartbeat_s, 3.0 * hb + 1e-9);
  EXPECT_LE(detect_s, 3.0 * hb + 1e-9);
  EXPECT_NE(motors->alarmText().find("l_knee_pitch"), std::string::npos);
  EXPECT_TRUE(state.fault[static_cast<std::size_t>(knee)] & hw::kFaultCommunication);
  // Safe stop: the other joints hold where they were, whatever the command says.
  const double hip_hold = state.q[hip];
  for (int i = 0; i < 40; ++i) {
    cmd.q_target[hip] += 0.01;
    cycle(cmd);
  }
  EXPECT_NEAR(state.q[hip], hip_hold, 2e-3);
  // The node returns: boot-up, configured again, enabled; then the safe stop can be released.
  rig->emulator().clearFault(knee);
  int k = 0;
  while (!motors->acknowledgeFaults() && k < 400) {
    cycle(cmd);
    ++k;
  }
  ASSERT_FALSE(motors->safeStopped()) << "not recovered after " << k << " cycles: " << motors->alarmText();
  std::printf("lost node: recovered %d cycles after it returned\n", k);
  EXPECT_EQ(state.fault[static_cast<std::size_t>(knee)], hw::kFaultNone);
  cmd = holdCommand(config, state);
  cmd.q_target[hip] += 0.05;
  for (int i = 0; i < 60; ++i) cycle(cmd);
  EXPECT_NEAR(state.q[hip], cmd.q_target[hip], 2e-3) << "commands pass again after the release";
}

TEST_F(CanMotorsTest, SilentNodeRaisesAlarmAndReturnsWithoutReboot) {
  const int ankle = jointIndex(config, "r_ankle_roll");
  hw::JointCommand cmd = holdCommand(config, state);
  for (int i = 0; i < 5; ++i) cycle(cmd);
  const double t_fault = state.t_s;
  rig->emulator().injectFault(ankle, NodeFault::Silence);
  int cycles = 0;
  while (!motors->safeStopped() && cycles < 200) {
    cycle(cmd);
    ++cycles;
  }
  ASSERT_TRUE(motors->safeStopped());
  EXPECT_LE(motors->alarmTime_s() - t_fault, 3.0 * config.heartbeat_period_s + 1e-9);
  const std::uint64_t boots = motors->master(1).stats().boots;
  rig->emulator().clearFault(ankle);
  int k = 0;
  while (!motors->acknowledgeFaults() && k < 200) {
    cycle(cmd);
    ++k;
  }
  EXPECT_FALSE(motors->safeStopped()) << motors->alarmText();
  EXPECT_EQ(motors->master(1).stats().boots, boots) << "a silent node does not reboot";
}

TEST_F(CanMotorsTest, EmcyOverCurrentSafeStopsAndNeedsAcknowledge) {
  const int elbow = jointIndex(config, "l_elbow_pitch");
  hw::JointCommand cmd = holdCommand(config, state);
  for (int i = 0; i < 5; ++i) cycle(cmd);
  const double t_fault = state.t_s;
  rig->emulator().injectFault(elbow, NodeFault::OverCurrent);
  int cycles = 0;
  while (!motors->safeStopped() && cycles < 100) {
    cycle(cmd);
    ++cycles;
  }
  ASSERT_TRUE(motors->safeStopped());
  std::printf("over-current: alarm %.3f s after the fault: %s\n", motors->alarmTime_s() - t_fault, motors->alarmText().c_str());
  // Detected by the node after over_current_time_s of PID time, EMCY at once, seen at the next read.
  EXPECT_LE(motors->alarmTime_s() - t_fault, config.buses[0].joints[0].motor.over_current_time_s + 2 * config.control_period_s + 1e-9);
  EXPECT_NE(motors->alarmText().find("0x2310"), std::string::npos);
  EXPECT_TRUE(state.fault[static_cast<std::size_t>(elbow)] & hw::kFaultDrive);
  // While the cause is present the fault reset is refused.
  for (int i = 0; i < 10; ++i) {
    EXPECT_FALSE(motors->acknowledgeFaults());
    cycle(cmd);
  }
  EXPECT_EQ(rig->emulator().snapshot(elbow).drive, canopen::DriveState::Fault);
  rig->emulator().clearFault(elbow);
  int k = 0;
  while (!motors->acknowledgeFaults() && k < 200) {
    cycle(cmd);
    ++k;
  }
  EXPECT_FALSE(motors->safeStopped()) << motors->alarmText();
  EXPECT_EQ(rig->emulator().snapshot(elbow).drive, canopen::DriveState::OperationEnabled);
}

TEST_F(CanMotorsTest, FollowingErrorIsReportedByEmcy) {
  const int hip = jointIndex(config, "l_hip_roll");
  hw::JointCommand cmd = holdCommand(config, state);
  rig->emulator().injectFault(hip, NodeFault::FollowingError);
  int cycles = 0;
  while (!motors->safeStopped() && cycles < 100) {
    cycle(cmd);
    ++cycles;
  }
  ASSERT_TRUE(motors->safeStopped());
  EXPECT_NE(motors->alarmText().find("0x8611"), std::string::npos) << motors->alarmText();
}

TEST_F(CanMotorsTest, GainsGoToTheNodeBySdo) {
  hw::JointCommand cmd = holdCommand(config, state);
  const int q = jointIndex(config, "waist_yaw");
  cmd.kp[q] = 123.5;
  for (int i = 0; i < 3; ++i) cycle(cmd);
  CanopenMaster& m = motors->master(2);
  ASSERT_TRUE(m.queueSdoRead(0, canopen::kPidGains, 1));
  for (int i = 0; i < 3; ++i) cycle(cmd);
  EXPECT_FLOAT_EQ(sdo::bitsFloat(m.node(0).last_read_value), 123.5f);
  const NodeSnapshot s = rig->emulator().snapshot(q);
  EXPECT_GT(s.counters.secondary_runs[static_cast<std::size_t>(SecondaryState::SetParameter)], 0u);
  EXPECT_GT(s.counters.secondary_runs[static_cast<std::size_t>(SecondaryState::ReadSensors)], 0u);
  cmd.kp[q] = -1.0;
  EXPECT_THROW(motors->write(cmd), std::invalid_argument);
}

TEST(CanMotorsWiring, OneLinkOrOneConnectionPerBusToTheSameHub) {
  // The master and the emulator each over one link (all buses in one packet) by default; per-bus
  // connections to the same hub (other tools, SocketCAN-like clients) give the same behaviour.
  const CanConfig config = test::smallConfig();
  for (const test::Wiring w : {test::Wiring::Link, test::Wiring::PerBus}) {
    Rig rig(config, EmulatorOptions{}, nullptr, w);
    auto motors = rig.motors(24, {}, w);
    ASSERT_TRUE(motors->start(400)) << (w == test::Wiring::Link ? "link" : "per bus");
    EXPECT_STREQ(motors->master(0).transport().kind(), w == test::Wiring::Link ? "userspace-link" : "userspace");
    hw::JointState s(24);
    motors->read(s);
    const hw::JointCommand hold = holdCommand(config, s);
    for (int i = 0; i < 20; ++i) {
      motors->write(hold);
      motors->read(s);
    }
    EXPECT_FALSE(motors->safeStopped()) << motors->alarmText();
    for (int b = 0; b < motors->numBuses(); ++b) {
      EXPECT_EQ(motors->master(b).stats().lockstep_timeouts, 0u);
      EXPECT_GT(rig.hubStats(b).frames, 20u * (1u + 2u * static_cast<unsigned>(config.buses[static_cast<std::size_t>(b)].joints.size())));
    }
    for (int q = 0; q < 24; ++q) EXPECT_EQ(s.fault[static_cast<std::size_t>(q)], hw::kFaultNone) << q;
  }
}

TEST(CanMotorsLog, WritesACandumpLogOfTheTraffic) {
  CanConfig config = test::smallConfig();
  Rig rig(config);
  const std::string path = std::string(WALK_BINARY_DIR) + "/can_motors_test.log";
  CanMotorsOptions o;
  o.log_path = path;
  {
    auto motors = rig.motors(24, o);
    ASSERT_TRUE(motors->start(400));
    hw::JointState s(24);
    motors->read(s);
    for (int i = 0; i < 10; ++i) {
      motors->write(holdCommand(config, s));
      motors->read(s);
    }
  }
  std::ifstream in(path);
  std::string line;
  int lines = 0, syncs = 0, tpdo = 0;
  while (std::getline(in, line)) {
    const CandumpRecord r = parseCandumpLine(line);
    ++lines;
    if (frameId(r.frame) == canopen::kSyncId) ++syncs;
    if (canopen::functionCode(frameId(r.frame)) == canopen::kTpdo1Base) ++tpdo;
  }
  EXPECT_GT(lines, 100);
  EXPECT_GE(syncs, 3 * 10);
  EXPECT_GE(tpdo, 24 * 10);
}

// Drives that keep the configuration's gains report them, so that the controller's stabiliser
// knows how stiff the joints are (WalkingController::setServoStiffness); with command_gains the
// joints get the command's kp and nothing is reported.
TEST(CanMotorsGains, OwnServoStiffnessIsTheDrivesKpUnlessTheCommandsGainsAreSent) {
  CanConfig config = test::smallConfig();
  config.command_gains = false;
  {
    Rig rig(config);
    const Eigen::VectorXd kp = rig.motors(24)->ownServoStiffness();
    ASSERT_EQ(kp.size(), 24);
    for (const BusConfig& b : config.buses)
      for (const JointCanConfig& j : b.joints) EXPECT_EQ(kp[j.q_index], j.gains.kp) << j.joint;
  }
  config.command_gains = true;
  Rig rig(config);
  EXPECT_EQ(rig.motors(24)->ownServoStiffness().size(), 0);
}

// The shipped configurations' leg drives are PD (+ the feed-forward torques): the stabiliser's foot
// damping and force difference control need legs that yield as springs of kp; with an integral
// term the two robots' CAN walks oscillated (docs/CAN.md).
TEST(CanMotorsGains, ShippedLegDrivesHaveNoIntegralTerm) {
  for (const std::string robot : {"small", "adult"}) {
    std::string urdf;
    try {
      urdf = robotUrdfPath(robot);
    } catch (const std::exception&) {
      continue;  // a robot not generated here
    }
    const Model model = loadUrdf(urdf);
    CanConfig config = loadCanConfig(test::configPath(robot));
    resolveJoints(config, model);
    EXPECT_FALSE(config.command_gains) << robot;
    int legs = 0;
    for (const Leg& leg : model.legs)
      for (int body : leg.body)
        for (const BusConfig& b : config.buses)
          for (const JointCanConfig& j : b.joints)
            if (j.q_index == Model::qIndex(body)) {
              ++legs;
              EXPECT_EQ(j.gains.ki, 0.0) << robot << " " << j.joint;
              EXPECT_GT(j.gains.kp, 0.0) << robot << " " << j.joint;
            }
    EXPECT_EQ(legs, 12) << robot;
  }
}

// The emulated robot's solver iterations (plant_solver_iterations): default 30, bad values named.
TEST(CanConfigPlant, SolverIterationsAreParsedAndChecked) {
  const std::string base = "buses: [{name: b, joints: [{joint: j, node: 1}]}]\n";
  EXPECT_EQ(parseCanConfig(base).plant_solver_iterations, 30);
  EXPECT_EQ(parseCanConfig(base + "plant_solver_iterations: 15\n").plant_solver_iterations, 15);
  for (const std::string bad : {"0", "-3", "many"}) {
    try {
      parseCanConfig(base + "plant_solver_iterations: " + bad + "\n");
      ADD_FAILURE() << bad << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("plant_solver_iterations"), std::string::npos) << e.what();
    }
  }
  EXPECT_EQ(test::smallConfig().plant_solver_iterations, 15);
}

}  // namespace
}  // namespace walk::can
