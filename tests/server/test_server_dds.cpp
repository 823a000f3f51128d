// The server over DDS on loopback: request -> reply round trips, rejections with reasons, one
// commanding client at a time, two robots on one domain, the state and scenario topics.
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <chrono>
#include <cmath>
#include <limits>
#include <thread>

#include "server_test_helpers.hpp"

namespace walk::server::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

class ServerDds : public ServerTest {
 protected:
  ServerDds() : ServerTest("rt", "alice", 5.0) {}
};

TEST_F(ServerDds, PingRoundTripRepliesWithTheSequenceNumber) {
  std::uint64_t first = 0;
  for (int i = 0; i < 20; ++i) {
    const Reply r = mustReply(commandRequest(command::kPing));
    EXPECT_TRUE(r.accepted) << r.reason;
    EXPECT_EQ(r.client_id, "alice");
    if (i == 0) first = r.seq;
    EXPECT_GT(first, 0u);
    EXPECT_EQ(r.seq, first + std::uint64_t(i));
    EXPECT_EQ(r.kind, RequestKind::command);
  }
}

TEST_F(ServerDds, StateIsPublishedWithRealContent) {
  auto s = client->latestState(5.0);
  ASSERT_TRUE(s);
  EXPECT_EQ(s->q.size(), std::size_t(server->options().session.model == "small" ? 24 : 50));
  EXPECT_EQ(s->q.size(), s->tau.size());
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  auto later = client->latestState(5.0);
  ASSERT_TRUE(later);
  EXPECT_GT(later->t_s, s->t_s);
  EXPECT_GT(later->cycle, s->cycle);
  // The small robot stands: pelvis above the ground, weight on the feet, COG between them.
  EXPECT_GT(later->X_WPelvis.p.z(), 0.1);
  EXPECT_EQ(later->mode, robot_mode::kStanding);
  EXPECT_TRUE(later->zmp_measured_valid);
  EXPECT_LT((later->p_WZmpMeasured.head<2>() - later->p_WCogActual.head<2>()).norm(), 0.03);
}

TEST_F(ServerDds, LateJoinerGetsTheCurrentScenario) {
  TerrainEditRequest add;
  add.object_id = "block";
  add.center_m = {0.5, 0.0, 0.01};
  add.size_m = {0.1, 0.2, 0.02};
  EXPECT_TRUE(mustReply(add).accepted);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  auto late = connect(options, "late");
  auto info = late->scenario(5.0);
  ASSERT_TRUE(info);
  EXPECT_EQ(info->model, "small");
  EXPECT_GE(info->revision, 2u);  // loaded, then edited
}

TEST_F(ServerDds, RejectsWithReasonsNamingFieldAndValue) {
  FootstepRequest nan_step = straightSteps({0, 0.04}, {0, -0.04}, 2, 0.03);
  nan_step.steps[1].p_WSole.x() = std::numeric_limits<double>::quiet_NaN();
  Reply r = mustReply(nan_step);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason, "footstep_data_list[1].location[0] is nan");

  FootstepRequest far = straightSteps({0, 0.04}, {0, -0.04}, 1, 0.0);
  far.steps[0].p_WSole = {0.6, -0.04, 0.0};
  r = mustReply(far);
  EXPECT_FALSE(r.accepted);
  EXPECT_THAT(r.reason, HasSubstr("step 0"));
  EXPECT_THAT(r.reason, HasSubstr("reach"));

  FootstepRequest out_of_range = straightSteps({0, 0.04}, {0, -0.04}, 1, 0.03);
  out_of_range.steps[0].swing_time_s = 60.0;
  r = mustReply(out_of_range);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason, "footstep_data_list[0].swing_duration is 60, outside [0, 10] (0: default)");

  FootstepRequest many = straightSteps({0, 0.04}, {0, -0.04}, 1, 0.03);
  many.steps.resize(10000, many.steps[0]);
  r = mustReply(many);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason, "footstep_data_list has 10000 footsteps, more than the limit of 1000");

  LoadScenarioRequest unknown;
  unknown.name = "no_such_scenario";
  r = mustReply(unknown);
  EXPECT_FALSE(r.accepted);
  EXPECT_THAT(r.reason, HasSubstr("scenario 'no_such_scenario' not found"));

  TerrainEditRequest ghost;
  ghost.action = terrain_action::kRemove;
  ghost.object_id = "ghost";
  r = mustReply(ghost);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason, "object_id 'ghost' is not a terrain object");

  TerrainEditRequest move_ghost = ghost;
  move_ghost.action = terrain_action::kMove;
  move_ghost.delta_m = {0.1, 0, 0};
  r = mustReply(move_ghost);
  EXPECT_FALSE(r.accepted);
  EXPECT_EQ(r.reason, "object_id 'ghost' is not a terrain object");

  CommandRequest bad_command = commandRequest(42);
  r = mustReply(bad_command);
  EXPECT_FALSE(r.accepted);
  EXPECT_THAT(r.reason, HasSubstr("command is 42"));

  LoadScenarioRequest bad_yaml;
  bad_yaml.yaml = "terrain: [{id: a, type: box, center: [0, 0], size: [1, 1, 1]}]";
  r = mustReply(bad_yaml);
  EXPECT_FALSE(r.accepted);
  EXPECT_THAT(r.reason, HasSubstr("scenario 'inline'"));

  // The server still serves.
  EXPECT_TRUE(mustReply(commandRequest(command::kPing)).accepted);
}

TEST_F(ServerDds, TerrainEditsAndScenarioLoadsAreApplied) {
  TerrainEditRequest add;
  add.object_id = "block";
  add.center_m = {0.5, 0.0, 0.01};
  add.size_m = {0.1, 0.2, 0.02};
  EXPECT_TRUE(mustReply(add).accepted);
  Reply dup = mustReply(add);
  EXPECT_FALSE(dup.accepted);
  EXPECT_EQ(dup.reason, "object_id 'block' already exists");
  TerrainEditRequest move = add;
  move.action = terrain_action::kMove;
  move.delta_m = {0.1, 0.0, 0.0};
  EXPECT_TRUE(mustReply(move).accepted);
  TerrainEditRequest remove = add;
  remove.action = terrain_action::kRemove;
  EXPECT_TRUE(mustReply(remove).accepted);
  EXPECT_FALSE(mustReply(remove).accepted);

  LoadScenarioRequest load;
  load.name = "plans/small_stairs";
  const Reply loaded = mustReply(load);
  EXPECT_TRUE(loaded.accepted) << loaded.reason;
  LoadScenarioRequest wrong_robot;
  wrong_robot.name = "plans/adult_stairs";
  const Reply refused = mustReply(wrong_robot);
  EXPECT_FALSE(refused.accepted);
  EXPECT_THAT(refused.reason, HasSubstr("robot is 'adult' but this server holds the 'small' robot"));
  LoadScenarioRequest reset;
  reset.reset = true;
  EXPECT_TRUE(mustReply(reset).accepted);
}

TEST_F(ServerDds, SecondClientIsRefusedWhileTheFirstHoldsControl) {
  auto bob = connect(options, "bob");
  EXPECT_TRUE(mustReply(commandRequest(command::kTakeControl)).accepted);
  auto r = bob->request(commandRequest(command::kAbort), 5.0);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->accepted);
  EXPECT_THAT(r->reason, HasSubstr("client 'bob' is not in control: another client holds control"));
  EXPECT_THAT(r->reason, Not(HasSubstr("alice")));
  r = bob->request(commandRequest(command::kTakeControl), 5.0);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->accepted);
  // Pings need no control.
  r = bob->request(commandRequest(command::kPing), 5.0);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->accepted);
  // Released: bob may command.
  EXPECT_TRUE(mustReply(commandRequest(command::kReleaseControl)).accepted);
  r = bob->request(commandRequest(command::kAbort), 5.0);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->accepted) << r->reason;
  // Now alice is refused.
  const Reply refused = mustReply(commandRequest(command::kAbort));
  EXPECT_FALSE(refused.accepted);
  EXPECT_THAT(refused.reason, HasSubstr("client 'alice' is not in control: another client holds control"));
}

TEST_F(ServerDds, ControlIsReleasedWhenTheHoldersWritersGoAway) {
  auto bob = connect(options, "bob");
  auto r = bob->request(commandRequest(command::kTakeControl), 5.0);
  ASSERT_TRUE(r);
  ASSERT_TRUE(r->accepted);
  EXPECT_FALSE(mustReply(commandRequest(command::kAbort)).accepted);
  bob.reset();  // bob's process ends: its writers are deleted
  bool accepted = false;
  for (int i = 0; i < 50 && !accepted; ++i) {
    accepted = mustReply(commandRequest(command::kAbort)).accepted;
    if (!accepted) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  EXPECT_TRUE(accepted) << "control not released after the holder's writers were deleted";
}

TEST(ServerDdsTwoRobots, TwoServersOnOneDomainAreDrivenIndependently) {
  ServerOptions a = testServerOptions("robota"), b = testServerOptions("robotb");
  Server server_a(a), server_b(b);
  server_a.start();
  server_b.start();
  auto ca = connect(a, "driver");
  auto cb = connect(b, "driver");
  TerrainEditRequest add;
  add.object_id = "only_on_a";
  add.center_m = {1.0, 0.0, 0.01};
  add.size_m = {0.1, 0.2, 0.02};
  auto ra = ca->request(add, 5.0);
  ASSERT_TRUE(ra);
  EXPECT_TRUE(ra->accepted);
  // The same id is new on robot b: the edit of a did not reach it.
  TerrainEditRequest remove = add;
  remove.action = terrain_action::kRemove;
  auto rb = cb->request(remove, 5.0);
  ASSERT_TRUE(rb);
  EXPECT_FALSE(rb->accepted);
  EXPECT_EQ(rb->reason, "object_id 'only_on_a' is not a terrain object");
  ra = ca->request(remove, 5.0);
  ASSERT_TRUE(ra);
  EXPECT_TRUE(ra->accepted);
  // Control is per robot: "driver" holds a; another client may command b.
  auto other = connect(b, "other");
  auto ro = other->request(commandRequest(command::kAbort), 5.0);
  ASSERT_TRUE(ro);
  EXPECT_FALSE(ro->accepted);  // "driver" took b's control with its remove above
  EXPECT_THAT(ro->reason, HasSubstr("client 'other' is not in control: another client holds control"));
  auto sa = ca->latestState(5.0), sb = cb->latestState(5.0);
  ASSERT_TRUE(sa);
  ASSERT_TRUE(sb);
  server_a.stop();
  server_b.stop();
}

}  // namespace
}  // namespace walk::server::test
