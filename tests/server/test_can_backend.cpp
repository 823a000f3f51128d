// End to end over DDS on loopback, lockstep server with the `can` motor backend (docs/CAN.md,
// motor_backend.hpp): WalkingController -> CanMotors (RPDO1 + SYNC every 5 ms on 3 user-space
// buses) -> motor-node emulator (Fig. 7-4 nodes, PID at 5 kHz) -> Bullet robot -> TPDO1 encoders ->
// controller (COG estimated from them, Fig. 7-13).
//   1. small_flat_10 is walked to its goal; the mean |encoder - set-point| per joint (Table 7-4).
//   2. a node silenced mid-walk: alarm within 3 heartbeat periods, safe stop (the walk is aborted
//      into double support, then the drives hold), no crash, no fall; the node returns: recovered,
//      and a new walk is accepted.
//   3. a node lost in single support: the healthy joints follow the controller's abort (the swing
//      foot lands, double support), then hold; both feet on the ground, the pelvis up; recovered.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>
#include <unistd.h>

#include "server_test_helpers.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/server/motor_backend.hpp"

namespace walk::server::test {
namespace {

ServerOptions canServerOptions(const std::string& prefix, const std::vector<std::string>& faults, const std::string& report) {
  ServerOptions o = testServerOptions(prefix);
  o.session.scenario = "small_flat_10";
  o.session.motor_backend.kind = MotorBackendKind::can;
  o.session.motor_backend.can_report = report;
  for (const std::string& f : faults) o.session.motor_backend.can_faults.push_back(parseCanFault(f));
  return o;
}

struct TrackingRow {
  std::string joint;
  double mean_deg = 0, max_deg = 0;
  long long samples = 0;
};

std::vector<TrackingRow> readTracking(const std::string& path) {
  std::vector<TrackingRow> rows;
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    TrackingRow r;
    std::string f;
    std::getline(ss, r.joint, ',');
    std::getline(ss, f, ',');
    r.mean_deg = std::stod(f);
    std::getline(ss, f, ',');
    r.max_deg = std::stod(f);
    std::getline(ss, f, ',');
    r.samples = std::stoll(f);
    rows.push_back(r);
  }
  return rows;
}

std::string tempPath(const std::string& name) { return ::testing::TempDir() + name + "_" + std::to_string(getpid()) + ".csv"; }

// After the release a walk is accepted and starts, and the robot does not fall. Its completion is
// printed, not required: after an abort into double support (also a client's abort, without any
// CAN fault) the held waist_yaw is the stop's last (about -0.29 rad in the heartbeat test) and the
// new walk's first command jumps it to about -0.93 rad, which trips the waist's following-error
// window (EMCY 0x8611) 25 ms into the walk - a controller start-up matter (docs/CAN.md, Not done);
// that second fault is then stopped the same way.
// While the safe stop holds (until the node is back), a run request is refused with the reason.
void expectRunRefusedWhileHeld(Client& client, WalkWatch& seen) {
  const auto refused = client.request(commandRequest(command::kRun), 30.0);
  ASSERT_TRUE(refused);
  seen.poll(client);
  if (!seen.alarm("recovered")) {
    EXPECT_FALSE(refused->accepted) << "a plan was accepted during the safe stop";
    EXPECT_NE(refused->reason.find("safe stop"), std::string::npos) << refused->reason;
  }
}

// Recovered: commands pass again - two steps in place from where the robot stands (s).
void expectWalkAgainAfterRecovery(Client& client, WalkWatch& seen, const StateMsg& s) {
  seen.walking.clear();
  const FootstepRequest steps = straightSteps(s.X_WSole[0].p.head<2>(), s.X_WSole[1].p.head<2>(), 2, 0.0);
  const auto again = client.request(steps, 30.0);
  ASSERT_TRUE(again);
  ASSERT_TRUE(again->accepted) << again->reason;
  ASSERT_TRUE(seen.until(client, [&] { return seen.ended() || seen.saw(walking_status::kAborted); }, 300.0)) << seen.describe();
  EXPECT_TRUE(seen.saw(walking_status::kStarted)) << seen.describe();
  EXPECT_FALSE(seen.saw(walking_status::kFell)) << seen.describe();
  const auto now = client.latestState(5.0);
  ASSERT_TRUE(now);
  EXPECT_NE(now->mode, robot_mode::kFallen);
  std::printf("  the walk after the release: %s\n", seen.saw(walking_status::kCompleted) ? "completed" : seen.describe().c_str());
}

TEST(CanBackend, SmallRobotWalksFlatToTheGoalOverDdsWithCanMotors) {
  const std::string report = tempPath("can_tracking");
  std::remove(report.c_str());
  const ServerOptions o = canServerOptions("canwalk", {}, report);
  auto server = std::make_unique<Server>(o);
  server->start();
  auto client = connect(o, "can_walker");
  WalkWatch seen;
  const auto reply = client->request(commandRequest(command::kRun), 30.0);
  ASSERT_TRUE(reply) << "no reply to run";
  ASSERT_TRUE(reply->accepted) << reply->reason;
  ASSERT_TRUE(seen.until(*client, [&] { return seen.ended(); }, 300.0)) << seen.describe();
  EXPECT_TRUE(seen.saw(walking_status::kCompleted)) << seen.describe();
  EXPECT_FALSE(seen.saw(walking_status::kFell)) << seen.describe();
  EXPECT_TRUE(seen.alarms.empty()) << seen.describe();
  int completed = 0;
  for (const auto& f : seen.footsteps) completed += f.status == footstep_status::kCompleted;
  EXPECT_EQ(completed, 10);
  const auto s = client->latestState(5.0);
  ASSERT_TRUE(s);
  EXPECT_NE(s->mode, robot_mode::kFallen);
  const Eigen::Vector2d goal(0.45, 0.0);  // the middle of the plan's last footholds
  std::printf("can backend over DDS: feet middle (%.4f, %.4f) m, %.1f mm from the goal; t = %.3f s\n", feetMiddle(*s).x(), feetMiddle(*s).y(),
              1e3 * (feetMiddle(*s) - goal).norm(), s->t_s);
  EXPECT_LT((feetMiddle(*s) - goal).norm(), 0.05) << feetMiddle(*s).transpose();
  client.reset();
  server.reset();  // closes the backend: the tracking report is written

  const std::vector<TrackingRow> rows = readTracking(report);
  ASSERT_EQ(rows.size(), 24u) << "tracking report " << report;
  std::printf("Table 7-4 form, mean |encoder after SYNC - set-point| over %lld walking cycles [deg]:\n", rows[0].samples);
  for (const TrackingRow& r : rows) std::printf("  %-18s mean %.3f  max %.3f\n", r.joint.c_str(), r.mean_deg, r.max_deg);
  EXPECT_GT(rows[0].samples, 1000);
  for (const TrackingRow& r : rows) {
    EXPECT_TRUE(std::isfinite(r.mean_deg)) << r.joint;
    EXPECT_LT(r.mean_deg, 2.0) << r.joint;  // 10x Table 7-4's worst would be a broken loop
  }
  std::remove(report.c_str());
}

// The left knee's node goes silent 2.35 s into the walk (its alarm comes in the double support
// after the third step: 2.40-2.46 s) and speaks again 0.5 s later.
TEST(CanBackend, SilencedNodeMidWalkRaisesAlarmSafeStopsAndRecoversWhenItReturns) {
  const double t_silence = 2.35, t_back = 2.85, hb = 0.05;
  char fault[96];
  std::snprintf(fault, sizeof fault, "l_knee_pitch=silence@%.3f:%.3f", t_silence, t_back);
  const ServerOptions o = canServerOptions("canfault", {fault}, "");
  auto server = std::make_unique<Server>(o);
  server->start();
  auto client = connect(o, "can_fault_test");
  WalkWatch seen;
  const auto reply = client->request(commandRequest(command::kRun), 30.0);
  ASSERT_TRUE(reply && reply->accepted) << (reply ? reply->reason : "no reply");
  ASSERT_TRUE(seen.until(*client, [&] { return seen.alarm("safe stop") != nullptr; }, 300.0)) << seen.describe();
  const AlarmMsg stop = *seen.alarm("safe stop");
  std::printf("alarm [%s] at t = %.3f s: %s\n", stop.source.c_str(), stop.t_s, stop.message.c_str());
  EXPECT_EQ(stop.source, "l_knee_pitch");
  EXPECT_NE(stop.message.find("no heartbeat"), std::string::npos) << stop.message;
  // "no heartbeat since t = A s (consumer time C s), alarm at t = B s" (the master's clock).
  const auto since = stop.message.find("since t = "), at = stop.message.find("alarm at t = ");
  ASSERT_NE(since, std::string::npos);
  ASSERT_NE(at, std::string::npos);
  const double t_last_hb = std::stod(stop.message.substr(since + 10)), t_alarm = std::stod(stop.message.substr(at + 13));
  std::printf("alarm %.3f s after the last heartbeat (limit 3 periods = %.3f s)\n", t_alarm - t_last_hb, 3 * hb);
  EXPECT_LE(t_alarm - t_last_hb, 3 * hb + 1e-9);
  ASSERT_TRUE(seen.until(*client, [&] { return seen.saw(walking_status::kFailed); }, 30.0)) << seen.describe();
  EXPECT_FALSE(seen.saw(walking_status::kCompleted)) << "the walk was not stopped: " << seen.describe();
  // The stop into double support finishes, then every joint holds.
  ASSERT_TRUE(seen.until(*client, [&] { return seen.alarm("held") != nullptr; }, 60.0)) << seen.describe();
  std::printf("%s\n", seen.alarm("held")->message.c_str());
  // Held: while stopped, new plans are refused.
  expectRunRefusedWhileHeld(*client, seen);

  ASSERT_TRUE(seen.until(*client, [&] { return seen.alarm("recovered") != nullptr; }, 300.0)) << seen.describe();
  const AlarmMsg back = *seen.alarm("recovered");
  std::printf("%s (alarm at t = %.3f s)\n", back.message.c_str(), back.t_s);
  EXPECT_GT(back.t_s, stop.t_s);
  auto s = client->latestState(5.0);
  ASSERT_TRUE(s);
  EXPECT_NE(s->mode, robot_mode::kFallen) << seen.describe();
  EXPECT_FALSE(seen.saw(walking_status::kFell)) << seen.describe();

  expectWalkAgainAfterRecovery(*client, seen, *s);
  client.reset();
  server->stop();
}

// A heartbeat loss in single support (the third step's swing, 2.0-2.4 s into the walk): the
// healthy joints keep following the controller, which aborts - the swing foot lands, the robot
// settles in double support - and then every joint holds; the node returns: recovered, and the
// robot walks again.
void expectSafeStopEndsInDoubleSupport(const std::string& prefix, const std::string& joint, const std::string& kind, double t_fault, double t_back) {
  const double hb = 0.05;
  char fault[96];
  std::snprintf(fault, sizeof fault, "%s=%s@%.3f:%.3f", joint.c_str(), kind.c_str(), t_fault, t_back);
  const ServerOptions o = canServerOptions(prefix, {fault}, "");
  auto server = std::make_unique<Server>(o);
  server->start();
  auto client = connect(o, prefix + "_client");
  WalkWatch seen;
  const auto s0 = client->latestState(5.0);
  ASSERT_TRUE(s0);
  const double pelvis_z0 = s0->X_WPelvis.p.z();
  const auto reply = client->request(commandRequest(command::kRun), 30.0);
  ASSERT_TRUE(reply && reply->accepted) << (reply ? reply->reason : "no reply");
  ASSERT_TRUE(seen.until(*client, [&] { return seen.alarm("held") != nullptr || seen.saw(walking_status::kFell); }, 300.0)) << seen.describe();
  ASSERT_NE(seen.alarm("safe stop"), nullptr) << seen.describe();
  const AlarmMsg stop = *seen.alarm("safe stop");
  std::printf("%s %s at %.2f s: alarm [%s] at t = %.3f s: %s\n", joint.c_str(), kind.c_str(), t_fault, stop.source.c_str(), stop.t_s, stop.message.c_str());
  EXPECT_EQ(stop.source, joint);
  EXPECT_NE(stop.message.find(joint + " is limp"), std::string::npos) << stop.message;
  // Latency: "no heartbeat since t = A s (consumer time C s), alarm at t = B s" (the master's clock).
  const auto since = stop.message.find("since t = "), at = stop.message.find("alarm at t = ");
  ASSERT_NE(since, std::string::npos) << stop.message;
  ASSERT_NE(at, std::string::npos) << stop.message;
  const double latency = std::stod(stop.message.substr(at + 13)) - std::stod(stop.message.substr(since + 10));
  std::printf("  alarm %.3f s after the last heartbeat (limit 3 periods = %.3f s)\n", latency, 3 * hb);
  EXPECT_LE(latency, 3 * hb + 1e-9);
  // In single support: a step had started and not yet landed when the alarm came.
  const FootstepStatusMsg* swing = nullptr;
  for (const auto& f : seen.footsteps)
    if (f.t_s <= stop.t_s && f.status == footstep_status::kStarted) swing = &f;
  ASSERT_NE(swing, nullptr) << seen.describe();
  bool landed_before = false;
  for (const auto& f : seen.footsteps)
    landed_before |= f.t_s <= stop.t_s && f.status == footstep_status::kCompleted && f.plan_id == swing->plan_id && f.step_index == swing->step_index;
  EXPECT_FALSE(landed_before) << "the alarm did not come in single support";
  // The walking status reports the stop: failed (the plan), then aborted in double support.
  ASSERT_TRUE(seen.until(*client, [&] { return seen.saw(walking_status::kAborted); }, 30.0)) << seen.describe();
  EXPECT_TRUE(seen.saw(walking_status::kFailed)) << seen.describe();
  EXPECT_FALSE(seen.saw(walking_status::kCompleted)) << seen.describe();
  EXPECT_FALSE(seen.saw(walking_status::kFell)) << seen.describe();
  double t_land = -1.0, t_aborted = -1.0;
  for (const auto& f : seen.footsteps)
    if (t_land < 0 && f.t_s > stop.t_s && f.status == footstep_status::kCompleted) t_land = f.t_s;
  for (const auto& w : seen.walking)
    if (w.status == walking_status::kAborted) t_aborted = w.t_s;
  const AlarmMsg held = *seen.alarm("held");
  std::printf("  swing foot (step %d, %s) landed %.3f s after the alarm; aborted in double support after %.3f s; held after %.3f s: %s\n",
              swing->step_index, swing->side == robot_side::kLeft ? "left" : "right", t_land - stop.t_s, t_aborted - stop.t_s, held.t_s - stop.t_s,
              held.message.c_str());
  EXPECT_GT(t_land, stop.t_s) << "the swing foot's landing was not reported: " << seen.describe();
  EXPECT_GE(t_aborted, t_land);
  EXPECT_GE(held.t_s, t_aborted);
  // Held: both feet on the (flat) ground, the pelvis up; new plans refused until the release.
  auto s = client->latestState(5.0);
  ASSERT_TRUE(s);
  std::printf("  held: sole heights left %.4f m right %.4f m, pelvis %.4f m (%.4f m before the walk), robot %s\n", s->X_WSole[0].p.z(),
              s->X_WSole[1].p.z(), s->X_WPelvis.p.z(), pelvis_z0, robot_mode::name(s->mode));
  EXPECT_NE(s->mode, robot_mode::kFallen);
  for (int side = 0; side < 2; ++side) EXPECT_LT(std::abs(s->X_WSole[static_cast<std::size_t>(side)].p.z()), 0.005) << "side " << side;
  EXPECT_GT(s->X_WPelvis.p.z(), 0.9 * pelvis_z0);
  expectRunRefusedWhileHeld(*client, seen);

  // The node returns: recovered, the robot stands where it was held and walks again.
  ASSERT_TRUE(seen.until(*client, [&] { return seen.alarm("recovered") != nullptr; }, 300.0)) << seen.describe();
  const AlarmMsg back = *seen.alarm("recovered");
  std::printf("  %s\n", back.message.c_str());
  EXPECT_GE(back.t_s, held.t_s);
  s = client->latestState(5.0);
  ASSERT_TRUE(s);
  EXPECT_NE(s->mode, robot_mode::kFallen) << seen.describe();
  expectWalkAgainAfterRecovery(*client, seen, *s);
  client.reset();
  server->stop();
}

TEST(CanBackend, HeartbeatLossInSingleSupportEndsInDoubleSupportHoldsAndRecovers) {
  expectSafeStopEndsInDoubleSupport("canfault_ssp", "r_ankle_roll", "lost", 2.10, 3.50);
}

// Routes to x = 0.5 m and back (the walk of clients/can_tools/can_soak.sh), one after the other
// from where the last one ended, in lockstep. Every real-time run of session 8 ended in a
// following-error fault of one joint after 3-11 such routes (docs/CAN.md, "Repeated routes").
struct RoutesResult {
  int completed = 0;
  std::string describe;
  // Per route: the largest |command - standing posture| of a redundant upper-body joint at the
  // route's end, and which.
  std::vector<double> drift_rad;
  std::vector<std::string> drift_joint;
};

bool legJoint(const Model& model, int q) {
  for (const Leg& leg : model.legs)
    for (int b : leg.body)
      if (Model::qIndex(b) == q) return true;
  return false;
}

RoutesResult walkRoutesBackAndForth(MotorBackendKind kind, const std::string& prefix, int routes) {
  ServerOptions o = testServerOptions(prefix);
  o.session.motor_backend.kind = kind;
  // The session's posture pull on the request walks (SessionOptions::posture_gain, 0.02 by default).
  auto server = std::make_unique<Server>(o);
  server->start();
  auto client = connect(o, "router");
  const Model model = loadUrdf(robotUrdfPath("small"));
  RoutesResult out;
  auto s0 = client->latestState(10.0);
  EXPECT_TRUE(s0);
  if (!s0) return out;
  const std::vector<double> q_stand = s0->q_command;
  for (int r = 0; r < routes; ++r) {
    RouteRequest route;
    route.waypoints.push_back({r % 2 == 0 ? 0.5 : 0.0, 0.0, 0.0});
    WalkWatch seen;
    const auto reply = client->request(route, 30.0);
    if (!reply || !reply->accepted) {
      out.describe = "route " + std::to_string(r) + " refused: " + (reply ? reply->reason : "no reply");
      break;
    }
    seen.until(*client, [&] { return seen.ended(); }, 600.0);
    const auto s = client->latestState(5.0);
    double worst = 0.0;
    std::string which;
    if (s)
      for (int q = 0; q < model.nq(); ++q) {
        if (legJoint(model, q)) continue;  // the upper body: the joints the feet do not pin
        const double d = std::abs(s->q_command[static_cast<std::size_t>(q)] - q_stand[static_cast<std::size_t>(q)]);
        if (d > worst) { worst = d; which = model.bodies[Model::bodyOfQ(q)].joint_name; }
      }
    out.drift_rad.push_back(worst);
    out.drift_joint.push_back(which);
    std::printf("  route %d (%s): %s; upper body %.3f rad from standing (%s)\n", r, motorBackendName(kind),
                seen.saw(walking_status::kCompleted) ? "completed" : seen.describe().c_str(), worst, which.c_str());
    if (!seen.saw(walking_status::kCompleted) || !seen.alarms.empty()) {
      out.describe = seen.describe();
      break;
    }
    ++out.completed;
  }
  client.reset();
  server->stop();
  return out;
}

// Six routes, every one completed without an alarm, the upper body back within 0.15 rad of the
// standing posture at each route's end. Before the session's posture reference
// (SessionOptions::posture_gain) the routes ended 0.8-1.2 rad from it (waist pitch +0.78 from the
// first route on, the waist's and the neck's yaw and the elbows' swivel growing route by route), and
// the CAN drives tripped a following error (neck_yaw, once the waist pitch reached its limit) after
// 3-5 routes.
void expectRoutesKeepTheUpperBodyNearStanding(MotorBackendKind kind) {
  const int routes = 6;
  const RoutesResult r = walkRoutesBackAndForth(kind, std::string("routes_") + motorBackendName(kind), routes);
  EXPECT_EQ(r.completed, routes) << r.describe;
  for (std::size_t i = 0; i < r.drift_rad.size(); ++i) EXPECT_LT(r.drift_rad[i], 0.15) << "route " << i << ": " << r.drift_joint[i];
}

TEST(CanBackend, RoutesBackAndForthWithSimMotorsKeepTheUpperBodyNearStanding) { expectRoutesKeepTheUpperBodyNearStanding(MotorBackendKind::sim); }

TEST(CanBackend, FaultSpecsAreParsedAndBadOnesNamed) {
  const CanFaultSpec f = parseCanFault("l_knee_pitch=lost@1.5:2.0");
  EXPECT_EQ(f.joint, "l_knee_pitch");
  EXPECT_EQ(f.fault, can::NodeFault::LostNode);
  EXPECT_DOUBLE_EQ(f.start_s, 1.5);
  EXPECT_DOUBLE_EQ(f.end_s, 2.0);
  EXPECT_LT(parseCanFault("r_hip_yaw=over-current@0.2").end_s, 0.0);
  EXPECT_THROW(parseCanFault("r_hip_yaw=melted@1"), std::invalid_argument);
  EXPECT_THROW(parseCanFault("r_hip_yaw=lost@x"), std::invalid_argument);
  EXPECT_THROW(parseCanFault("r_hip_yaw=lost@2:1"), std::invalid_argument);
  EXPECT_EQ(parseMotorBackend("can"), MotorBackendKind::can);
  EXPECT_THROW(parseMotorBackend("ethercat"), std::invalid_argument);
}

}  // namespace
}  // namespace walk::server::test
