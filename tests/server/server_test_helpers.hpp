#pragma once
// A server on loopback with a robot namespace unique to the test process and a per-process DDS
// domain id, plus a client for it.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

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

// The middle of the two soles in x, y.
inline Eigen::Vector2d feetMiddle(const StateMsg& s) { return 0.5 * (s.X_WSole[0].p + s.X_WSole[1].p).head<2>(); }

// A lockstep server per test (robot namespace from `prefix`) and one client for it: the fixture of
// the DDS, walk and terrain re-plan tests.
class ServerTest : public ::testing::Test {
 protected:
  ServerTest(std::string prefix, std::string client_id, double reply_timeout_s)
      : prefix_(std::move(prefix)), client_id_(std::move(client_id)), reply_timeout_s_(reply_timeout_s) {}
  void SetUp() override {
    options = testServerOptions(prefix_);
    server = std::make_unique<Server>(options);
    server->start();
    client = connect(options, client_id_);
  }
  void TearDown() override {
    client.reset();
    server->stop();
  }
  Reply mustReply(Request r) {
    auto reply = client->request(std::move(r), reply_timeout_s_);
    EXPECT_TRUE(reply) << "no reply within " << reply_timeout_s_ << " s";
    return reply.value_or(Reply{});
  }
  ServerOptions options;
  std::unique_ptr<Server> server;
  std::unique_ptr<Client> client;

 private:
  std::string prefix_;
  std::string client_id_;
  double reply_timeout_s_;
};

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

// Everything a client saw of one walk: walking and footstep status, alarms.
struct WalkWatch {
  std::vector<WalkingStatusMsg> walking;
  std::vector<FootstepStatusMsg> footsteps;
  std::vector<AlarmMsg> alarms;
  bool saw(std::uint8_t status) const {
    for (const auto& w : walking)
      if (w.status == status) return true;
    return false;
  }
  bool ended() const { return saw(walking_status::kCompleted) || saw(walking_status::kFell) || saw(walking_status::kFailed); }
  int completedSteps() const {
    int n = 0;
    for (const auto& f : footsteps) n += f.status == footstep_status::kCompleted;
    return n;
  }
  // The first alarm whose message starts with prefix, or null.
  const AlarmMsg* alarm(const std::string& prefix) const {
    for (const auto& a : alarms)
      if (a.message.rfind(prefix, 0) == 0) return &a;
    return nullptr;
  }
  void poll(Client& c) {
    for (auto& w : c.takeWalkingStatus()) walking.push_back(std::move(w));
    for (auto& f : c.takeFootstepStatus()) footsteps.push_back(std::move(f));
    for (auto& a : c.takeAlarms()) alarms.push_back(std::move(a));
  }
  // Polls until pred() or wall timeout; returns pred().
  template <typename P>
  bool until(Client& c, P pred, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      poll(c);
      if (pred()) return true;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    poll(c);
    return pred();
  }
  std::string describe() const {
    std::string s;
    char t[32];
    for (const auto& w : walking) {
      std::snprintf(t, sizeof t, "%.3f s ", w.t_s);
      s += t + std::string(walking_status::name(w.status)) + " (" + w.detail + "); ";
    }
    for (const auto& a : alarms) {
      std::snprintf(t, sizeof t, "%.3f s ", a.t_s);
      s += t + std::string("alarm [") + a.source + "]: " + a.message + "; ";
    }
    return s;
  }
};

}  // namespace walk::server::test
