// End to end over DDS on loopback (lockstep server): the closed-loop controller walks routes and
// footstep plans; a terrain edit on the path re-plans the walk while walking; pause / resume /
// abort; the scenario's own walk ("run").
#include <gtest/gtest.h>
#include <gmock/gmock.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>

#include "server_test_helpers.hpp"
#include "walk/server/loop_clock.hpp"
#include "walk/server/session.hpp"

namespace walk::server::test {
namespace {

using ::testing::HasSubstr;

class ServerWalk : public ServerTest {
 protected:
  ServerWalk() : ServerTest("walk", "walker_test", 10.0) {}
  WalkWatch watch;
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

// Issue 6's "a route over stairs is walked to the goal": the small robot's stairs (scenario
// small_stairs: 3 treads of 3 cm up, 3 down), a route across them; the server plans the footsteps
// over the current terrain (RoutePlanner: one step per tread, the sole 5 mm from every edge, a
// longer double support at each step down) with the scenario's stair timing.
TEST_F(ServerWalk, RouteOverStairsIsWalkedToTheGoal) {
  LoadScenarioRequest load;
  load.name = "small_stairs";
  const Reply loaded = mustReply(load);
  ASSERT_TRUE(loaded.accepted) << loaded.reason;
  RouteRequest route;
  route.waypoints = {{0.85, 0.0, 0.0}};
  const Reply r = mustReply(route);
  ASSERT_TRUE(r.accepted) << r.reason;
  double max_sole_z = 0.0;
  auto ended = [&] {
    if (auto st = client->latestState(0.0))
      max_sole_z = std::max({max_sole_z, st->X_WSole[0].p.z(), st->X_WSole[1].p.z()});
    return watch.saw(walking_status::kCompleted) || watch.saw(walking_status::kFell) || watch.saw(walking_status::kFailed);
  };
  ASSERT_TRUE(watch.until(*client, ended, 120.0)) << watch.describe();
  EXPECT_TRUE(watch.saw(walking_status::kCompleted)) << watch.describe();
  EXPECT_FALSE(watch.saw(walking_status::kFell)) << watch.describe();
  EXPECT_GE(watch.completedSteps(), 12);  // at least one step per tread, up and down, and the closing step
  EXPECT_GT(max_sole_z, 0.085);           // it stood on the top tread (0.09 m)
  // Settled on the ground beyond the stairs.
  std::optional<StateMsg> s;
  const double t_end = watch.walking.back().t_s;
  do {
    s = client->latestState(5.0);
  } while (s && s->t_s < t_end + 1.0);
  ASSERT_TRUE(s);
  EXPECT_NE(s->mode, robot_mode::kFallen) << watch.describe();
  EXPECT_LT((feetMiddle(*s) - Eigen::Vector2d(0.85, 0.0)).norm(), 0.05) << feetMiddle(*s).transpose();
  EXPECT_NEAR(s->X_WSole[0].p.z(), 0.0, 0.004);
  EXPECT_NEAR(s->X_WSole[1].p.z(), 0.0, 0.004);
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


// Issue 6, "applied from the current state without a jump": a walk aborted mid-walk stops in
// double support and stands; a new walk then starts from the posture the robot holds. Lockstep
// Session without DDS (sim motors); the commands of every cycle are read from the session.
void newWalkAfterAnAbortStartsWithoutAJump(MotorBackendKind motors) {
  EventQueue events(1 << 16);
  SessionOptions so;
  so.motor_backend.kind = motors;
  Session session(so, events);
  const int nq = session.model().nq();
  const int waist = Model::qIndex(session.model().jointIndex("waist_yaw"));
  ReplyTo none;
  Event e;
  std::vector<std::uint8_t> statuses;
  std::vector<std::string> alarms;
  auto cycle = [&] {
    session.beginCycle();
    session.step();
    while (events.pop(e)) {
      if (e.type == Event::Type::walking) statuses.push_back(e.status);
      if (e.type == Event::Type::alarm) alarms.emplace_back(e.text.c_str());
    }
  };
  auto saw = [&](std::uint8_t st) { return std::find(statuses.begin(), statuses.end(), st) != statuses.end(); };
  // Largest per-cycle change of each joint command over `cycles` cycles (the first from the held command).
  auto largestSteps = [&](int cycles, Eigen::VectorXd& largest, std::vector<double>* waist_q) {
    largest = Eigen::VectorXd::Zero(nq);
    Eigen::VectorXd prev = session.lastCommand().q_target;
    for (int i = 0; i < cycles; ++i) {
      cycle();
      const Eigen::VectorXd& q = session.lastCommand().q_target;
      largest = largest.cwiseMax((q - prev).cwiseAbs());
      if (waist_q) waist_q->push_back(q(waist));
      prev = q;
    }
  };
  RouteRequest route;
  route.waypoints = {{0.35, 0.0, 0.0}};
  ASSERT_FALSE(session.route(route, monotonicSeconds(), none).reason);
  // The first walk's own largest per-cycle command change (from standing, over its first 20 cycles).
  Eigen::VectorXd first_walk, walking;
  largestSteps(20, first_walk, nullptr);
  // ... and over its steps up to the abort (the largest step the walking motion itself needs).
  Eigen::VectorXd prev = session.lastCommand().q_target;
  walking = Eigen::VectorXd::Zero(nq);
  for (int i = 0; i < 4000 && session.stepsCompleted() < 3; ++i) {
    cycle();
    walking = walking.cwiseMax((session.lastCommand().q_target - prev).cwiseAbs());
    prev = session.lastCommand().q_target;
  }
  ASSERT_GE(session.stepsCompleted(), 3);
  ASSERT_FALSE(session.abort(monotonicSeconds()).reason);
  Eigen::VectorXd stopping = Eigen::VectorXd::Zero(nq);  // the stop plan's take-over and ramp
  for (int i = 0; i < 4000 && !saw(walking_status::kAborted) && !saw(walking_status::kFell); ++i) {
    cycle();
    stopping = stopping.cwiseMax((session.lastCommand().q_target - prev).cwiseAbs());
    prev = session.lastCommand().q_target;
  }
  ASSERT_TRUE(saw(walking_status::kAborted));
  for (int i = 0; i < 400; ++i) cycle();  // stands
  ASSERT_EQ(session.mode(), robot_mode::kStanding);
  const Eigen::VectorXd held = session.lastCommand().q_target;

  route.waypoints = {{0.0, 0.0, 0.0}};
  statuses.clear();
  ASSERT_FALSE(session.route(route, monotonicSeconds(), none).reason);
  Eigen::VectorXd largest;
  std::vector<double> waist_q;
  largestSteps(20, largest, &waist_q);
  Eigen::VectorXd later;  // cycles 20..100 (the start blend runs 0.3 s = 60 cycles)
  largestSteps(80, later, nullptr);
  std::string waist_text;
  for (double q : waist_q) waist_text += std::to_string(q) + " ";
  for (int j = 0; j < nq; ++j)
    std::printf("joint %2d %-16s held %+.3f max step: first walk 20 cycles %.4f, walking %.4f; new walk 20 cycles %.4f, cycles 20-100 %.4f\n", j,
                session.model().bodies[Model::bodyOfQ(j)].joint_name.c_str(), held(j), first_walk(j), walking(j), largest(j), later(j));
  std::printf("waist yaw held %+.3f, new walk: %s\n", held(waist), waist_text.c_str());
  std::printf("waist yaw max step while stopping %.4f (walking %.4f)\n", stopping(waist), walking(waist));
  // The waist yaw's own largest per-cycle change while walking is 0.053 rad (the L_z row swings
  // the upper body against the legs); a start from standing needs far less (0.0011 rad in the
  // first walk's first 20 cycles). The jump of issue 6 was 0.24 rad in one cycle.
  EXPECT_LT(largest(waist), 0.05) << "waist yaw held at " << held(waist) << ", new walk's commands: " << waist_text;
  // No joint steps further in a cycle than the walking motion itself does (floor 1 mrad).
  for (int j = 0; j < nq; ++j)
    EXPECT_LE(largest(j), std::max(walking(j), 1e-3)) << session.model().bodies[Model::bodyOfQ(j)].joint_name;
  for (int i = 0; i < 8000 && !saw(walking_status::kCompleted) && !saw(walking_status::kFell) && !saw(walking_status::kFailed); ++i)
    cycle();
  EXPECT_TRUE(saw(walking_status::kCompleted));
  EXPECT_FALSE(saw(walking_status::kFell));
  for (const std::string& a : alarms) ADD_FAILURE() << "alarm: " << a;
}

// Issue 15, "planned joint speeds above the velocity limit pass silently": a footstep request is
// planned as asked (the re-plan latency is kept), then its joint speeds are checked by a follow-up
// job (scenario::velocityTimedGait); 0.35 s steps of the small robot drive its knees about 1.3x
// over their 7 rad/s, so the walk is re-planned slower before its first step and says so; the same
// steps at the default timing are left as they are. Lockstep Session without DDS.
struct TimingRun {
  std::vector<std::string> replanned, started;
  bool completed = false, fell = false;
  int cycles = 0;
  std::string note;
};

TimingRun walkFourSteps(double swing_s, double transfer_s) {
  EventQueue events(1 << 16);
  SessionOptions so;
  Session session(so, events);
  StateSample st(session.model().nq());
  session.fillState(st);
  FootstepRequest r;
  r.default_swing_time_s = swing_s;
  r.default_transfer_time_s = transfer_s;
  for (int k = 0; k < 4; ++k) {
    Footstep f;
    f.side = k % 2 == 0 ? robot_side::kRight : robot_side::kLeft;
    const Pose& X = st.X_WSole[f.side == robot_side::kLeft ? 0 : 1];
    f.p_WSole = {X.p.x() + 0.05 * std::min(k + 1, 3), X.p.y(), X.p.z()};
    r.steps.push_back(f);
  }
  ReplyTo none;
  TimingRun out;
  const HandlerResult h = session.footsteps(r, monotonicSeconds(), none);
  if (h.reason) {
    ADD_FAILURE() << "footsteps rejected: " << *h.reason;
    return out;
  }
  Event e;
  for (; out.cycles < 6000 && !out.completed && !out.fell; ++out.cycles) {
    session.beginCycle();
    session.step();
    while (events.pop(e)) {
      if (e.type != Event::Type::walking) continue;
      if (e.status == walking_status::kReplanned) out.replanned.emplace_back(e.text.c_str());
      if (e.status == walking_status::kStarted) out.started.emplace_back(e.text.c_str());
      out.completed = out.completed || e.status == walking_status::kCompleted;
      out.fell = out.fell || e.status == walking_status::kFell || e.status == walking_status::kFailed;
    }
  }
  out.note = session.timingNote();
  return out;
}

TEST(ServerWalkSession, FootstepsFasterThanTheJointVelocityLimitsAreReTimedBeforeTheyAreWalked) {
  const TimingRun fast = walkFourSteps(0.28, 0.07);
  ASSERT_EQ(fast.replanned.size(), 1u) << "notes: " << fast.note;
  EXPECT_THAT(fast.replanned[0], HasSubstr("re-timed for the joint velocity limits: steps "));
  EXPECT_THAT(fast.note, HasSubstr("re-timed for the joint velocity limits"));
  EXPECT_TRUE(fast.completed);
  EXPECT_FALSE(fast.fell);
  const TimingRun usual = walkFourSteps(0.0, 0.0);  // the robot's request defaults
  EXPECT_TRUE(usual.replanned.empty()) << usual.replanned.front();
  EXPECT_EQ(usual.note, "");
  EXPECT_TRUE(usual.completed);
  EXPECT_FALSE(usual.fell);
  std::printf("fast: %d cycles (%s); usual: %d cycles\n", fast.cycles, fast.replanned[0].c_str(), usual.cycles);
}

TEST(ServerWalkSession, NewWalkAfterAnAbortStartsFromTheHeldPostureWithoutAJump) {
  newWalkAfterAnAbortStartsWithoutAJump(MotorBackendKind::sim);
}

// The `can` motors (emulated CANopen drives): the jump tripped a following-error EMCY 25 ms into
// the new walk.
TEST(ServerWalkSession, NewWalkAfterAnAbortOnCanMotorsRaisesNoAlarm) {
  newWalkAfterAnAbortStartsWithoutAJump(MotorBackendKind::can);
}

}  // namespace
}  // namespace walk::server::test
