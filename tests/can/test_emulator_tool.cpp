// The walk-can-emulator tool as a separate process: it hosts the bus hubs and acts as every node;
// CanMotors in this process brings the robot up and holds it over the user-space bus; the tool's
// candump log is readable. The child is stopped with SIGTERM and reaped (nothing left behind).
#include <csignal>
#include <cstdio>
#include <fstream>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "can_rig.hpp"
#include "walk/can/candump_log.hpp"

namespace walk::can {
namespace {

#ifdef WALK_CAN_EMULATOR
// 40 cycles holding the measured posture: no node faults and no safe stop.
void expectHoldsWithoutFault(CanMotors& motors) {
  hw::JointState s(24);
  motors.read(s);
  hw::JointCommand hold(24);
  hold.q_target = s.q;
  hold.kp.setConstant(300.0);
  hold.kd.setConstant(3.0);
  for (int i = 0; i < 40; ++i) {
    motors.write(hold);
    motors.read(s);
  }
  for (std::uint32_t f : s.fault) EXPECT_EQ(f, hw::kFaultNone);
  EXPECT_FALSE(motors.safeStopped());
}

TEST(EmulatorTool, ServesTheRobotFromAnotherProcess) {
  const CanConfig config = test::smallConfig();
  const std::string prefix = "@walk-can-tool-" + std::to_string(getpid()) + "-";
  const std::string log_path = std::string(WALK_BINARY_DIR) + "/can_emulator_tool_test.log";
  const std::string config_path = test::configPath("small");
  int out[2];
  ASSERT_EQ(pipe(out), 0);
  const pid_t child = fork();
  if (child == 0) {
    dup2(out[1], STDOUT_FILENO);
    close(out[0]);
    close(out[1]);
    execl(WALK_CAN_EMULATOR, WALK_CAN_EMULATOR, "--config", config_path.c_str(), "--host-hubs", "--hub-prefix", prefix.c_str(), "--log", log_path.c_str(),
          "--duration-s", "60", static_cast<char*>(nullptr));
    _exit(127);
  }
  ASSERT_GT(child, 0);
  close(out[1]);
  char line[512] = {};
  FILE* from_child = fdopen(out[0], "r");
  ASSERT_NE(std::fgets(line, sizeof line, from_child), nullptr) << "the emulator printed nothing";
  EXPECT_EQ(std::string(line).rfind("ready", 0), 0u) << line;
  EXPECT_NE(std::string(line).find("link=" + prefix + "link"), std::string::npos) << line;
  {
    CanMotorsOptions o;
    for (const BusConfig& b : config.buses) o.hub_addresses.push_back(prefix + b.name);
    CanMotors motors(config, 24, o);
    for (const std::string& r : motors.transportReasons()) std::printf("%s\n", r.c_str());
    ASSERT_TRUE(motors.start(400));
    expectHoldsWithoutFault(motors);
  }
  {  // the same robot over the tool's link address: every bus on one connection
    CanMotorsOptions o;
    o.hub_link_address = prefix + "link";
    CanMotors motors(config, 24, o);
    for (const std::string& r : motors.transportReasons()) {
      std::printf("%s\n", r.c_str());
      EXPECT_NE(r.find("user-space link at " + o.hub_link_address), std::string::npos) << r;
    }
    ASSERT_TRUE(motors.start(400));
    EXPECT_STREQ(motors.master(2).transport().kind(), "userspace-link");
    expectHoldsWithoutFault(motors);
  }
  kill(child, SIGTERM);
  int status = 0;
  ASSERT_EQ(waitpid(child, &status, 0), child);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
  std::fclose(from_child);
  std::ifstream in(log_path);
  int lines = 0;
  std::string l;
  while (std::getline(in, l)) {
    parseCandumpLine(l);
    ++lines;
  }
  EXPECT_GT(lines, 40 * 3 * 2) << "SYNCs and PDOs of three buses in the tool's log";
  // Bus arithmetic mode: exit 0 when every bus fits.
  EXPECT_EQ(std::system((std::string(WALK_CAN_EMULATOR) + " --bus-load --config " + config_path + " > /dev/null").c_str()), 0);
}
#endif

}  // namespace
}  // namespace walk::can
