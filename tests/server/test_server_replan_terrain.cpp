// Terrain edits while walking, over DDS on loopback (lockstep server, issue 17): the server
// re-plans on an edit that touches the robot's swept volume ahead of the current step (ground,
// overhead, sideways), and when it cannot, it stops in double support saying which obstacle.
//  - an overhead bar lowered into the robot's way: re-planned around it, or stopped safely with
//    the bar named; never a fall (a link touching the bar is a fall);
//  - a stair raised by 1 cm (`terrain move` dz = 0.01: the top rises, the box stays on the
//    ground) while the robot walks toward it: re-planned, walked up onto the higher top.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "server_test_helpers.hpp"

namespace walk::server::test {
namespace {

class ServerReplanTerrain : public ServerTest {
 protected:
  ServerReplanTerrain() : ServerTest("replan_terrain", "replan_terrain_test", 10.0) {}
  bool ended() const {
    return watch.saw(walking_status::kCompleted) || watch.saw(walking_status::kFell) || watch.saw(walking_status::kAborted);
  }
  // The state once the robot stands still after the walk.
  std::optional<StateMsg> settled() {
    std::optional<StateMsg> s;
    do {
      s = client->latestState(5.0);
    } while (s && s->mode == robot_mode::kWalking);
    return s;
  }
  WalkWatch watch;
};

TEST_F(ServerReplanTerrain, OverheadBarLoweredWhileWalkingIsAvoidedOrStopsSafely) {
  // A bar across the way, 1.2 m up (far above the small robot), then lowered to 0.30 m: lower than
  // the robot needs to pass under even crouched (~0.36 m), and too long to walk around.
  TerrainEditRequest add;
  add.object_id = "bar";
  add.object_type = terrain_type::kOverhead;
  add.center_m = {0.40, 0.0, 1.25};
  add.size_m = {0.05, 4.0, 0.1};
  ASSERT_TRUE(mustReply(add).accepted);
  RouteRequest route;
  route.waypoints = {{0.70, 0.0, 0.0}};
  const Reply r = mustReply(route);
  ASSERT_TRUE(r.accepted) << r.reason;
  ASSERT_TRUE(watch.until(*client, [&] { return watch.completedSteps() >= 2; }, 30.0)) << watch.describe();
  TerrainEditRequest lower;
  lower.action = terrain_action::kMove;
  lower.object_id = "bar";
  lower.delta_m = {0.0, 0.0, -0.95};
  const Reply edit = mustReply(lower);
  ASSERT_TRUE(edit.accepted) << edit.reason;
  ASSERT_TRUE(watch.until(*client, [&] { return ended(); }, 90.0)) << watch.describe();
  EXPECT_FALSE(watch.saw(walking_status::kFell)) << watch.describe();
  EXPECT_EQ(watch.alarm("fall"), nullptr) << watch.describe();
  // It cannot pass: the re-plan fails naming the bar, and the robot stops in double support.
  bool named = false;
  for (const auto& w : watch.walking)
    if (w.status == walking_status::kFailed)
      named = w.detail.find("terrain edit: re-plan failed") != std::string::npos &&
              w.detail.find("unreachable: 'bar'") != std::string::npos;
  EXPECT_TRUE(named) << watch.describe();
  EXPECT_TRUE(watch.saw(walking_status::kAborted)) << watch.describe();
  const auto s = settled();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->mode, robot_mode::kStanding) << watch.describe();
  EXPECT_LT(std::max(s->X_WSole[0].p.x(), s->X_WSole[1].p.x()), 0.40) << watch.describe();  // short of the bar
}

// A bar short enough to walk around (0.16 m across the way), lowered to 0.30 m after two steps:
// re-planned around it (the head room kept within the body's half width from its collision
// geometry, GaitLimits::body_half_width_m, of the soles), or stopped safely naming it. DISABLED_
// before (passed once; in a full test_server run on a loaded machine the
// path around let l_shoulder_roll_link touch the bar, when the search still stopped on the clock);
// 4 of 4 runs passed at load 11 on s9-route.
TEST_F(ServerReplanTerrain, ShortBarLoweredWhileWalkingIsWalkedAround) {
  TerrainEditRequest add;
  add.object_id = "bar";
  add.object_type = terrain_type::kOverhead;
  add.center_m = {0.40, 0.0, 1.25};
  add.size_m = {0.05, 0.16, 0.1};
  ASSERT_TRUE(mustReply(add).accepted);
  RouteRequest route;
  route.waypoints = {{0.70, 0.0, 0.0}};
  ASSERT_TRUE(mustReply(route).accepted);
  ASSERT_TRUE(watch.until(*client, [&] { return watch.completedSteps() >= 2; }, 30.0)) << watch.describe();
  TerrainEditRequest lower;
  lower.action = terrain_action::kMove;
  lower.object_id = "bar";
  lower.delta_m = {0.0, 0.0, -0.95};
  ASSERT_TRUE(mustReply(lower).accepted);
  ASSERT_TRUE(watch.until(*client, [&] { return ended(); }, 120.0)) << watch.describe();
  EXPECT_FALSE(watch.saw(walking_status::kFell)) << watch.describe();
  EXPECT_EQ(watch.alarm("fall"), nullptr) << watch.describe();
  EXPECT_TRUE(watch.saw(walking_status::kReplanned)) << watch.describe();
  // Re-planned around it (or, if that plan failed, stopped safely naming the bar).
  const bool completed = watch.saw(walking_status::kCompleted);
  const auto s = settled();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->mode, robot_mode::kStanding) << watch.describe();
  if (completed) {
    EXPECT_LT((feetMiddle(*s) - Eigen::Vector2d(0.70, 0.0)).norm(), 0.05) << feetMiddle(*s).transpose();
  } else {
    bool named = false;
    for (const auto& w : watch.walking)
      if (w.status == walking_status::kFailed) named = w.detail.find("'bar'") != std::string::npos;
    EXPECT_TRUE(named) << watch.describe();
  }
}

TEST_F(ServerReplanTerrain, StairRaisedByOneCentimetreWhileWalkingTowardItIsWalkedUp) {
  TerrainEditRequest add;
  add.object_id = "stair";
  add.center_m = {0.45, 0.0, 0.01};
  add.size_m = {0.30, 0.50, 0.02};  // top 2 cm, from x = 0.30
  ASSERT_TRUE(mustReply(add).accepted);
  RouteRequest route;
  route.waypoints = {{0.48, 0.0, 0.0}};
  ASSERT_TRUE(mustReply(route).accepted);
  ASSERT_TRUE(watch.until(*client, [&] { return watch.completedSteps() >= 2; }, 30.0)) << watch.describe();
  TerrainEditRequest raise;
  raise.action = terrain_action::kMove;
  raise.object_id = "stair";
  raise.delta_m = {0.0, 0.0, 0.01};
  const Reply edit = mustReply(raise);
  ASSERT_TRUE(edit.accepted) << edit.reason;
  ASSERT_TRUE(watch.until(*client, [&] { return ended(); }, 90.0)) << watch.describe();
  EXPECT_FALSE(watch.saw(walking_status::kFell)) << watch.describe();
  EXPECT_TRUE(watch.saw(walking_status::kReplanned)) << watch.describe();
  EXPECT_TRUE(watch.saw(walking_status::kCompleted)) << watch.describe();
  const auto s = settled();
  ASSERT_TRUE(s);
  EXPECT_EQ(s->mode, robot_mode::kStanding);
  EXPECT_NEAR(s->X_WSole[0].p.z(), 0.03, 0.004) << watch.describe();  // on the raised top, not 2 cm
  EXPECT_NEAR(s->X_WSole[1].p.z(), 0.03, 0.004) << watch.describe();
  EXPECT_LT((feetMiddle(*s) - Eigen::Vector2d(0.48, 0.0)).norm(), 0.05) << feetMiddle(*s).transpose();
}

TEST_F(ServerReplanTerrain, BoxBelowTheGroundIsRefusedNamingIt) {
  TerrainEditRequest add;
  add.object_id = "sunk";
  add.center_m = {0.45, 0.0, -0.05};
  add.size_m = {0.30, 0.50, 0.02};
  const Reply r = mustReply(add);
  EXPECT_FALSE(r.accepted);
  EXPECT_NE(r.reason.find("'sunk'"), std::string::npos) << r.reason;
  EXPECT_NE(r.reason.find("below the ground"), std::string::npos) << r.reason;
}

}  // namespace
}  // namespace walk::server::test
