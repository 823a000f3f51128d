// The plan topic (docs/SERVER.md, "The plan topic"), the server's terrain on the scenario topic and
// the commanded joints on the state topic, over DDS on loopback (lockstep server).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>

#include "server_test_helpers.hpp"

namespace walk::server::test {
namespace {

class ServerPlan : public ServerTest {
 protected:
  ServerPlan() : ServerTest("plan", "planner-test", 30.0) {}
  WalkWatch watch;

  // The newest plan whose plan id is `id` (plans are keep-last 1: an older one is replaced).
  std::optional<PlanInfo> planWithId(Client& c, std::uint64_t id, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    std::optional<PlanInfo> last;
    while (std::chrono::steady_clock::now() < end) {
      if (auto p = c.plan(0.05)) last = std::move(p);
      if (last && last->plan_id == id) return last;
      watch.poll(c);
    }
    return last && last->plan_id == id ? last : std::nullopt;
  }
  std::uint64_t startedPlanId() const {
    for (auto it = watch.walking.rbegin(); it != watch.walking.rend(); ++it)
      if (it->status == walking_status::kStarted) return it->plan_id;
    return 0;
  }
};

// Every footstep the server reports for a plan (status/footstep) lands where the plan said, on
// the foot it said, when it said.
void expectStatusesMatchPlan(const WalkWatch& watch, const PlanInfo& plan, int* matched) {
  const double tol_s = 0.0101;  // two control periods: a status is sent after the cycle it happened in
  for (const auto& f : watch.footsteps) {
    if (f.plan_id != plan.plan_id) continue;
    ASSERT_GE(f.step_index, 0);
    ASSERT_LT(f.step_index, static_cast<int>(plan.footsteps.size()));
    const PlannedFootstep& p = plan.footsteps[static_cast<std::size_t>(f.step_index)];
    EXPECT_EQ(f.side, p.side) << "step " << f.step_index;
    EXPECT_LT((f.desired.p - p.X_WSole.p).norm(), 1e-9) << "step " << f.step_index << ": status " << f.desired.p.transpose()
                                                      << ", plan " << p.X_WSole.p.transpose();
    EXPECT_LT((f.desired.R - p.X_WSole.R).norm(), 1e-9) << "step " << f.step_index;
    if (f.status == footstep_status::kStarted && !(plan.replanned && f.step_index == 0))
      EXPECT_NEAR(f.t_s, p.lift_off_s, tol_s) << "step " << f.step_index;
    if (f.status == footstep_status::kCompleted) EXPECT_NEAR(f.t_s, p.touch_down_s, tol_s) << "step " << f.step_index;
    ++*matched;
  }
}

void expectPlanIsConsistent(const PlanInfo& plan) {
  ASSERT_FALSE(plan.phases.empty());
  EXPECT_NEAR(plan.phases.front().t0_s, plan.start_s, 1e-9);
  EXPECT_NEAR(plan.phases.back().t1_s, plan.end_s, 1e-9);
  int ssp = 0;
  for (std::size_t i = 0; i < plan.phases.size(); ++i) {
    EXPECT_LE(plan.phases[i].t0_s, plan.phases[i].t1_s);
    if (i > 0) EXPECT_NEAR(plan.phases[i].t0_s, plan.phases[i - 1].t1_s, 1e-9) << "phase " << i;
    ssp += plan.phases[i].phase == 1;
  }
  EXPECT_EQ(ssp, static_cast<int>(plan.footsteps.size()));  // one SSP per footstep
  for (std::size_t i = 0; i < plan.footsteps.size(); ++i) {
    const PlannedFootstep& f = plan.footsteps[i];
    EXPECT_LT(f.lift_off_s, f.touch_down_s) << "step " << i;
    EXPECT_LT(f.touch_down_s, f.transfer_end_s) << "step " << i;
    if (i > 0) EXPECT_NEAR(f.lift_off_s, plan.footsteps[i - 1].transfer_end_s, 1e-9) << "step " << i;
  }
}

TEST_F(ServerPlan, RouteRequestPublishesThePlanWhoseFootholdsTheWalkLands) {
  const auto standing = client->plan(5.0);  // the scenario's set-up: no plan
  ASSERT_TRUE(standing);
  EXPECT_EQ(standing->kind, plan_kind::kNone);
  EXPECT_TRUE(standing->footsteps.empty());
  const auto state = client->latestState(5.0);
  ASSERT_TRUE(state);
  EXPECT_LT((standing->X_WSoleInitial[0].p - state->X_WSole[0].p).norm(), 0.005);

  RouteRequest route;
  route.waypoints = {{0.30, 0.1, 0.0}};
  const Reply r = mustReply(route);
  ASSERT_TRUE(r.accepted) << r.reason;
  ASSERT_TRUE(watch.until(*client, [&] { return startedPlanId() != 0; }, 10.0)) << watch.describe();
  const auto plan = planWithId(*client, startedPlanId(), 10.0);
  ASSERT_TRUE(plan) << "no plan message with the started walk's plan id " << startedPlanId();
  EXPECT_EQ(plan->kind, plan_kind::kRoute);
  EXPECT_FALSE(plan->replanned);
  EXPECT_GT(plan->revision, standing->revision);
  ASSERT_GE(plan->footsteps.size(), 4u);
  expectPlanIsConsistent(*plan);
  // The route's goal: the last two footholds straddle (0.30, 0.1).
  const auto& fs = plan->footsteps;
  const Eigen::Vector2d last_mid = 0.5 * (fs[fs.size() - 1].X_WSole.p + fs[fs.size() - 2].X_WSole.p).head<2>();
  EXPECT_LT((last_mid - Eigen::Vector2d(0.30, 0.1)).norm(), 0.03) << last_mid.transpose();

  ASSERT_TRUE(watch.until(*client, [&] { return watch.ended(); }, 120.0)) << watch.describe();
  EXPECT_TRUE(watch.saw(walking_status::kCompleted)) << watch.describe();
  int matched = 0;
  expectStatusesMatchPlan(watch, *plan, &matched);
  EXPECT_EQ(matched, 2 * static_cast<int>(fs.size())) << "a started and a completed status per planned footstep";

  // A late joiner gets the same plan (transient local, keep last 1).
  auto late = connect(options, "late");
  const auto again = late->plan(5.0);
  ASSERT_TRUE(again);
  EXPECT_EQ(again->plan_id, plan->plan_id);
  EXPECT_EQ(again->revision, plan->revision);
  ASSERT_EQ(again->footsteps.size(), fs.size());
  EXPECT_LT((again->footsteps.back().X_WSole.p - fs.back().X_WSole.p).norm(), 1e-12);

  // A reset: the plan is none again.
  LoadScenarioRequest reset;
  reset.reset = true;
  ASSERT_TRUE(mustReply(reset).accepted);
  std::optional<PlanInfo> after;
  for (int i = 0; i < 100 && !(after && after->kind == plan_kind::kNone); ++i) after = client->plan(0.05);
  ASSERT_TRUE(after);
  EXPECT_EQ(after->kind, plan_kind::kNone);
  EXPECT_TRUE(after->footsteps.empty());
}

TEST_F(ServerPlan, ARouteWhileWalkingPublishesTheReplannedPlan) {
  RouteRequest route;
  route.waypoints = {{0.40, 0.0, 0.0}};
  ASSERT_TRUE(mustReply(route).accepted);
  ASSERT_TRUE(watch.until(*client, [&] { return watch.completedSteps() >= 2; }, 60.0)) << watch.describe();
  const std::uint64_t first = startedPlanId();
  route.waypoints = {{0.25, 0.15, 0.3}};
  const Reply r = mustReply(route);
  ASSERT_TRUE(r.accepted) << r.reason;
  ASSERT_TRUE(watch.until(*client, [&] { return startedPlanId() != first; }, 30.0)) << watch.describe();
  const auto plan = planWithId(*client, startedPlanId(), 10.0);
  ASSERT_TRUE(plan);
  EXPECT_TRUE(plan->replanned);
  EXPECT_EQ(plan->kind, plan_kind::kRoute);
  expectPlanIsConsistent(*plan);
  ASSERT_TRUE(watch.until(*client, [&] { return watch.ended(); }, 120.0)) << watch.describe();
  EXPECT_TRUE(watch.saw(walking_status::kCompleted)) << watch.describe();
  int matched = 0;
  expectStatusesMatchPlan(watch, *plan, &matched);
  EXPECT_GE(matched, 2 * static_cast<int>(plan->footsteps.size()) - 1);  // the carried step started in the old plan
  const auto& fs = plan->footsteps;
  ASSERT_GE(fs.size(), 2u);
  const Eigen::Vector2d last_mid = 0.5 * (fs[fs.size() - 1].X_WSole.p + fs[fs.size() - 2].X_WSole.p).head<2>();
  EXPECT_LT((last_mid - Eigen::Vector2d(0.25, 0.15)).norm(), 0.03) << last_mid.transpose();
}

TEST_F(ServerPlan, AnotherClientsTerrainEditIsOnTheScenarioTopic) {
  auto observer = connect(options, "observer");
  ASSERT_TRUE(observer->scenario(5.0));
  TerrainEditRequest add;
  add.object_id = "block";
  add.center_m = {0.5, 0.1, 0.3};  // rested by the server: its top at 0.31, its bottom on the ground
  add.size_m = {0.1, 0.2, 0.02};
  add.yaw_rad = 0.2;
  ASSERT_TRUE(mustReply(add).accepted);
  std::optional<ScenarioInfo> info;
  for (int i = 0; i < 100 && !(info && info->terrain.find("block")); ++i) info = observer->scenario(0.05);
  ASSERT_TRUE(info && info->terrain.find("block")) << "the observer never saw the block";
  const terrain::TerrainObject& o = *info->terrain.find("block");
  EXPECT_NEAR(o.center_xy_m.x(), 0.5, 1e-12);
  EXPECT_NEAR(o.center_xy_m.y(), 0.1, 1e-12);
  EXPECT_NEAR(o.yaw_rad, 0.2, 1e-12);
  EXPECT_NEAR(o.top_z_m, 0.31, 1e-12);
  EXPECT_NEAR(o.bottom_z_m, 0.0, 1e-12);  // rested by the server (the request's box spans 0.29 .. 0.31)
  EXPECT_NEAR(info->terrain.groundHeight(0.5, 0.1), 0.31, 1e-9);

  TerrainEditRequest move = add;
  move.action = terrain_action::kMove;
  move.delta_m = {0.1, 0.0, 0.0};
  ASSERT_TRUE(mustReply(move).accepted);
  for (int i = 0; i < 100 && !(info && info->terrain.find("block") && info->terrain.find("block")->center_xy_m.x() > 0.55); ++i)
    if (auto s = observer->scenario(0.05)) info = std::move(s);
  ASSERT_TRUE(info->terrain.find("block"));
  EXPECT_NEAR(info->terrain.find("block")->center_xy_m.x(), 0.6, 1e-12);

  TerrainEditRequest remove = add;
  remove.action = terrain_action::kRemove;
  ASSERT_TRUE(mustReply(remove).accepted);
  for (int i = 0; i < 100 && info->terrain.find("block"); ++i)
    if (auto s = observer->scenario(0.05)) info = std::move(s);
  EXPECT_FALSE(info->terrain.find("block"));
}

TEST_F(ServerPlan, StateCarriesTheCommandedJoints) {
  const auto s = client->latestState(5.0);
  ASSERT_TRUE(s);
  ASSERT_EQ(s->q_command.size(), s->q.size());
  ASSERT_EQ(s->q_dot_command.size(), s->q.size());
  // Standing under the servos: the measured joints near the command (the feed-forward torques hold it).
  double worst = 0.0;
  for (std::size_t i = 0; i < s->q.size(); ++i) worst = std::max(worst, std::abs(s->q_command[i] - s->q[i]));
  EXPECT_LT(worst, 0.05);
  double norm = 0.0;
  for (double v : s->q_command) norm += v * v;
  EXPECT_GT(norm, 0.0);  // the standing posture, not zeros
}

}  // namespace
}  // namespace walk::server::test
