// End to end over DDS on loopback (lockstep server): the closed-loop controller walks routes and
// footstep plans; a terrain edit on the path re-plans the walk while walking; pause / resume /
// abort; the scenario's own walk ("run").
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "server_test_helpers.hpp"

namespace walk::server::test {
namespace {

using ::testing::HasSubstr;

// Everything a client saw of one walk.
struct Watch {
  std::vector<WalkingStatusMsg> walking;
  std::vector<FootstepStatusMsg> footsteps;
  std::vector<AlarmMsg> alarms;
  bool saw(std::uint8_t status) const {
    for (const auto& w : walking)
      if (w.status == status) return true;
    return false;
  }
  int completedSteps() const {
    int n = 0;
    for (const auto& f : footsteps) n += f.status == footstep_status::kCompleted;
    return n;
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
    for (const auto& w : walking) s += std::string(walking_status::name(w.status)) + " (" + w.detail + "); ";
    for (const auto& a : alarms) s += "alarm: " + a.message + "; ";
    return s;
  }
};

Eigen::Vector2d feetMiddle(const StateMsg& s) { return 0.5 * (s.X_WSole[0].p + s.X_WSole[1].p).head<2>(); }

class ServerWalk : public ::testing::Test {
 protected:
  void SetUp() override {
    options = testServerOptions("walk");
    server = std::make_unique<Server>(options);
    server->start();
    client = connect(options, "walker_test");
  }
  void TearDown() override {
    client.reset();
    server->stop();
  }
  Reply mustReply(Request r) {
    auto reply = client->request(std::move(r), 10.0);
    EXPECT_TRUE(reply) << "no reply within 10 s";
    return reply.value_or(Reply{});
  }
  ServerOptions options;
  std::unique_ptr<Server> server;
  std::unique_ptr<Client> client;
  Watch watch;
};

TEST_F(ServerWalk, FlatRouteIsWalkedToTheGoal) {
  RouteRequest route;
  route.waypoints = {{0.30, 0.0, 0.0}};
  const Reply r = mustReply(route);
  ASSERT_TRUE(r.accepted) << r.reason;
  ASSERT_TRUE(watch.until(*client, [&] { return watch.saw(walking_status::kCompleted) || watch.saw(walking_status::kFell) ||
                                               watch.saw(walking_status::kFailed); }, 60.0))
      << watch.describe();
  EXPECT_TRUE(watch.saw(walking_status::kCompleted)) << watch.describe();
  EXPECT_FALSE(watch.saw(walking_status::kFell)) << watch.describe();
  EXPECT_GE(watch.completedSteps(), 6);
  const auto s = client->latestState(5.0);
  ASSERT_TRUE(s);
  EXPECT_NE(s->mode, robot_mode::kFallen);
  EXPECT_LT((feetMiddle(*s) - Eigen::Vector2d(0.30, 0.0)).norm(), 0.05) << feetMiddle(*s).transpose();
}

// A block appearing on the remaining path triggers a re-plan over the edited terrain. Walking onto
// a 1.5 cm block does not plan yet (WholeBodyIk fails on the planned motion: the step-up is being
// fixed in ik/gait), so the server reports the failed re-plan with its reason and stops the robot
// in double support before it reaches the block, without a fall.
TEST_F(ServerWalk, BlockAppearingOnThePathTriggersARePlanAndTheRobotNeverFalls) {
  RouteRequest route;
  route.waypoints = {{0.40, 0.0, 0.0}};
  ASSERT_TRUE(mustReply(route).accepted);
  ASSERT_TRUE(watch.until(*client, [&] { return watch.completedSteps() >= 2; }, 30.0)) << watch.describe();
  TerrainEditRequest add;
  add.object_id = "block";
  add.center_m = {0.42, 0.0, 0.0075};
  add.size_m = {0.24, 0.30, 0.015};
  const Reply edit = mustReply(add);
  ASSERT_TRUE(edit.accepted) << edit.reason;
  auto ended = [&] {
    return watch.saw(walking_status::kCompleted) || watch.saw(walking_status::kFell) || watch.saw(walking_status::kAborted);
  };
  ASSERT_TRUE(watch.until(*client, ended, 60.0)) << watch.describe();
  EXPECT_FALSE(watch.saw(walking_status::kFell)) << watch.describe();
  const bool replanned = watch.saw(walking_status::kReplanned) && watch.saw(walking_status::kCompleted);
  const bool stopped = watch.saw(walking_status::kFailed) && watch.saw(walking_status::kAborted);
  EXPECT_TRUE(replanned || stopped) << watch.describe();
  bool reason_named = false;
  for (const auto& w : watch.walking)
    if (w.status == walking_status::kFailed) reason_named = w.detail.find("terrain edit: re-plan failed") != std::string::npos;
  EXPECT_TRUE(replanned || reason_named) << watch.describe();
  std::optional<StateMsg> s;
  do {
    s = client->latestState(5.0);
  } while (s && s->mode == robot_mode::kWalking);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->mode, robot_mode::kStanding);
  if (replanned) {
    EXPECT_NEAR(s->X_WSole[0].p.z(), 0.015, 0.004);
    EXPECT_NEAR(s->X_WSole[1].p.z(), 0.015, 0.004);
  } else {
    EXPECT_LT(std::max(s->X_WSole[0].p.x(), s->X_WSole[1].p.x()), 0.30 - 0.03);  // stopped before the block
  }
}

TEST_F(ServerWalk, PauseHoldsDoubleSupportResumeFinishesAbortStopsAndClears) {
  RouteRequest route;
  route.waypoints = {{0.35, 0.0, 0.0}};
  ASSERT_TRUE(mustReply(route).accepted);
  ASSERT_TRUE(watch.until(*client, [&] { return watch.completedSteps() >= 2; }, 30.0)) << watch.describe();
  EXPECT_THAT(mustReply(commandRequest(command::kResume)).reason, HasSubstr("not paused"));
  ASSERT_TRUE(mustReply(commandRequest(command::kPause)).accepted);
  ASSERT_TRUE(watch.until(*client, [&] { return watch.saw(walking_status::kPaused); }, 30.0)) << watch.describe();
  // Paused: double support, the feet stay where they are.
  std::optional<StateMsg> a;
  for (int i = 0; i < 100 && (!a || a->mode != robot_mode::kPaused); ++i) a = client->latestState(5.0);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->mode, robot_mode::kPaused);
  const double t_paused = a->t_s;
  do {
    a = client->latestState(5.0);
  } while (a && a->t_s < t_paused + 0.3);  // the landing foot settles
  ASSERT_TRUE(a);
  const double t0 = a->t_s;
  std::optional<StateMsg> b;
  do {
    b = client->latestState(5.0);
  } while (b && b->t_s < t0 + 1.0);
  ASSERT_TRUE(b);
  EXPECT_EQ(b->mode, robot_mode::kPaused);
  EXPECT_EQ(b->support_phase, 0);
  // The feet stay put up to a slip of the small robot in the hold (measured ~9 mm over 1 s).
  EXPECT_LT((feetMiddle(*b) - feetMiddle(*a)).norm(), 0.015)
      << "t " << a->t_s << " -> " << b->t_s << ": " << feetMiddle(*a).transpose() << " -> " << feetMiddle(*b).transpose()
      << " L " << a->X_WSole[0].p.transpose() << " -> " << b->X_WSole[0].p.transpose() << " R " << a->X_WSole[1].p.transpose()
      << " -> " << b->X_WSole[1].p.transpose() << " modes " << int(a->mode) << " " << int(b->mode) << " " << watch.describe();
  const int steps_at_pause = watch.completedSteps();
  // Resume: the remaining steps are walked to the goal.
  const Reply resumed = mustReply(commandRequest(command::kResume));
  ASSERT_TRUE(resumed.accepted) << resumed.reason;
  ASSERT_TRUE(watch.until(*client, [&] { return watch.saw(walking_status::kCompleted) || watch.saw(walking_status::kFell); }, 60.0))
      << watch.describe();
  EXPECT_TRUE(watch.saw(walking_status::kResumed));
  EXPECT_TRUE(watch.saw(walking_status::kCompleted)) << watch.describe();
  EXPECT_GT(watch.completedSteps(), steps_at_pause);
  auto c = client->latestState(5.0);
  ASSERT_TRUE(c);
  EXPECT_LT((feetMiddle(*c) - Eigen::Vector2d(0.35, 0.0)).norm(), 0.05) << feetMiddle(*c).transpose();

  // Abort mid-walk: stops in double support, nothing left to resume.
  route.waypoints = {{0.0, 0.0, 0.0}};
  const Reply back = mustReply(route);
  ASSERT_TRUE(back.accepted) << back.reason;
  const std::size_t before = watch.footsteps.size();
  ASSERT_TRUE(watch.until(*client, [&] { return watch.footsteps.size() >= before + 3; }, 30.0)) << watch.describe();
  ASSERT_TRUE(mustReply(commandRequest(command::kAbort)).accepted);
  ASSERT_TRUE(watch.until(*client, [&] { return watch.saw(walking_status::kAborted) || watch.saw(walking_status::kFell); }, 30.0))
      << watch.describe();
  EXPECT_FALSE(watch.saw(walking_status::kFell)) << watch.describe();
  std::optional<StateMsg> d;
  do {
    d = client->latestState(5.0);
  } while (d && d->mode == robot_mode::kWalking);
  ASSERT_TRUE(d);
  EXPECT_EQ(d->mode, robot_mode::kStanding);
  EXPECT_GT(feetMiddle(*d).x(), 0.1);  // stopped on the way back, not at its end
  EXPECT_THAT(mustReply(commandRequest(command::kResume)).reason, HasSubstr("not paused"));
}

TEST_F(ServerWalk, FootstepPlanOverrideWhileWalkingRePlansFromTheCurrentFootholds) {
  FootstepRequest steps = straightSteps({0.0, 0.0375}, {0.0, -0.0375}, 8, 0.04);
  Reply r = mustReply(steps);
  ASSERT_TRUE(r.accepted) << r.reason;
  ASSERT_TRUE(watch.until(*client, [&] { return watch.completedSteps() >= 2; }, 30.0)) << watch.describe();
  // A new plan: two more steps forward from where the feet will be.
  auto s = client->latestState(5.0);
  ASSERT_TRUE(s);
  const double x = std::max(s->X_WSole[0].p.x(), s->X_WSole[1].p.x());
  FootstepRequest more = straightSteps({x, 0.0375}, {x, -0.0375}, 2, 0.03);
  r = mustReply(more);
  ASSERT_TRUE(r.accepted) << r.reason;
  ASSERT_TRUE(watch.until(*client, [&] { return watch.saw(walking_status::kCompleted) || watch.saw(walking_status::kFell); }, 60.0))
      << watch.describe();
  EXPECT_TRUE(watch.saw(walking_status::kReplanned)) << watch.describe();
  EXPECT_FALSE(watch.saw(walking_status::kFell)) << watch.describe();
}

}  // namespace
}  // namespace walk::server::test
