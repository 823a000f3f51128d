#pragma once
// A server on loopback with a robot namespace unique to the test process and a per-process DDS
// domain id, plus a client for it.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "walk/server/client.hpp"
#include "walk/server/dds_domain.hpp"
#include "walk/server/server.hpp"

namespace walk::server::test {

inline ServerOptions testServerOptions(const std::string& prefix, ClockMode clock = ClockMode::lockstep) {
  ServerOptions o;
  o.robot = uniqueRobotName(prefix);
  o.domain_id = testDomainId();
  o.clock = clock;
  return o;
}

inline std::unique_ptr<Client> connect(const ServerOptions& server, const std::string& client_id = "") {
  ClientOptions c;
  c.robot = server.robot;
  c.domain_id = server.domain_id;
  c.client_id = client_id;
  auto client = std::make_unique<Client>(c);
  EXPECT_TRUE(client->waitForServer(5.0)) << "no server for robot " << server.robot;
  return client;
}

inline CommandRequest commandRequest(std::uint8_t cmd) {
  CommandRequest c;
  c.command = cmd;
  return c;
}

// A short straight walk for the small robot from its standing feet: n steps of step_m.
inline FootstepRequest straightSteps(const Eigen::Vector2d& left_xy, const Eigen::Vector2d& right_xy, int n, double step_m) {
  FootstepRequest r;
  for (int i = 0; i < n; ++i) {
    Footstep f;
    f.side = i % 2 == 0 ? robot_side::kRight : robot_side::kLeft;
    const Eigen::Vector2d& base = f.side == robot_side::kRight ? right_xy : left_xy;
    const double x = base.x() + std::min(n - 1, i + 1) * step_m;
    f.p_WSole = Eigen::Vector3d(x, base.y(), 0.0);
    r.steps.push_back(f);
  }
  return r;
}

}  // namespace walk::server::test
