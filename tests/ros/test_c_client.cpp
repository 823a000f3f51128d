// A client written in C from docs/DDS.md alone (tests/ros/c_client/walk_route_c.c), with ROS 2's
// default QoS and naming, walks a route on a lockstep walk-server (issue 19). Before issue 19 its
// route writer matched no reader (the request readers required a 1 s liveliness lease; ROS 2's
// default lease is infinite).
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <sstream>
#include <thread>

#include "walk/server/dds_domain.hpp"
#include "walk/server/server_process.hpp"

using namespace walk::server;

TEST(RosCClient, CClientWithRos2DefaultQosWalksARoute) {
  const std::string robot = uniqueRobotName("rosc");
  const std::string domain = std::to_string(testDomainId());
  const std::string dir = std::string(WALK_BINARY_DIR) + "/tests";
  ServerProcess server(defaultServerExecutable(""), {"--robot", robot, "--domain", domain, "--clock", "lockstep"},
                       dir + "/ros_c_client_server_" + robot + ".log");
  const std::string log = dir + "/ros_c_client_" + robot + ".log";
  ServerProcess client(WALK_ROUTE_C, {robot, domain, "0.3"}, log);
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(150);
  while (client.alive() && std::chrono::steady_clock::now() < end) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  const bool finished = !client.alive();
  const int rc = client.stop();
  std::ifstream in(log);
  std::ostringstream text;
  text << in.rdbuf();
  EXPECT_TRUE(finished) << "the C client did not finish within 150 s\n" << text.str();
  EXPECT_EQ(rc, 0) << text.str();
  EXPECT_NE(text.str().find("completed, feet at"), std::string::npos) << text.str();
}
