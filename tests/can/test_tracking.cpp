// Table 7-4 on the emulator: the small robot's planned flat walk (offline WalkPlanner on
// scenarios/plans/small_flat_10.yaml) replayed through CanMotors against the motor-node emulator
// in lockstep over the user-space bus. The load on each motor is the joint torque of the planned
// motion (Newton-Euler of the plan, walk_plan_dynamics.hpp), as when the robot walks on the
// ground (experiment 2). Mean absolute tracking error per joint: the encoder reading the master
// receives after each SYNC against the planned angle for that instant.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "../walk/walk_test_helpers.hpp"
#include "can_rig.hpp"

namespace walk::can {
namespace {

struct PlannedWalk {
  gait::test::Walk walk;
  gait::WalkDynamics dyn;
};

const PlannedWalk& smallFlatWalk() {
  static const PlannedWalk w = [] {
    PlannedWalk p;
    const Model& model = test::smallModel();
    p.walk = gait::test::runWalk(model, gait::loadFootstepPlan(gait::test::planPath("small_flat_10.yaml")), gait::test::walkOptionsFor("small"));
    p.dyn = gait::walkDynamics(model, p.walk.limits, p.walk.gait, p.walk.plan);
    return p;
  }();
  return w;
}

struct Tracking {
  Eigen::VectorXd mean_abs_error_rad, max_abs_error_rad;
  int samples = 0;
  bool faults = false;
  int ip_underflows = 0, ip_overflows = 0;
  std::vector<int> worst_sample;
};

// lead: IP set-points sent ahead (0 = CSP).
Tracking replay(CanConfig config, bool feed_forward, int lead) {
  const PlannedWalk& pw = smallFlatWalk();
  const gait::WalkPlan& plan = pw.walk.plan;
  EXPECT_TRUE(plan.success) << plan.message;
  EXPECT_NEAR(plan.dt_s, config.control_period_s, 1e-12);
  const int n = static_cast<int>(plan.q[0].size());
  test::Rig rig(config);
  // The robot is held (no load) while the drives come up, then its weight is on the motors.
  for (int q = 0; q < n; ++q) rig.emulator().setMechanismPosition(q, plan.q[0][q]);
  auto motors = rig.motors(n);
  EXPECT_TRUE(motors->start(400));
  hw::JointState s(n);
  motors->read(s);
  hw::JointCommand cmd(n);
  for (const BusConfig& b : config.buses)
    for (const JointCanConfig& j : b.joints) {
      cmd.kp[j.q_index] = j.gains.kp;
      cmd.kd[j.q_index] = j.gains.kd;
    }
  const int N = static_cast<int>(plan.size());
  // Put the weight on the motors and let the servos settle (0.5 s at the initial posture, the
  // robot standing) before the walk starts: the error of the walk, not of the landing.
  cmd.q_target = plan.q[0];
  for (int q = 0; q < n; ++q) rig.emulator().setLoadTorque(q, pw.dyn.tau[0][q]);
  for (int i = 0; i < 100; ++i) {  // (IP: one set-point in, one out per SYNC)
    motors->write(cmd);
    motors->read(s);
  }
  auto commandFor = [&](int k) {
    const int kk = std::min(k, N - 1);
    cmd.q_target = plan.q[static_cast<std::size_t>(kk)];
    // The velocity offset (0x60B1) as the controller sends it: the set-points' backward difference.
    cmd.q_dot_target = (plan.q[static_cast<std::size_t>(kk)] - plan.q[static_cast<std::size_t>(std::max(kk - 1, 0))]) / plan.dt_s;
    cmd.tau_ff = feed_forward ? pw.dyn.tau[static_cast<std::size_t>(kk)] : Eigen::VectorXd::Zero(n);
  };
  for (int k = 1; k <= lead; ++k) {
    commandFor(k);
    motors->pushSetpoint(cmd);
  }
  Tracking r;
  r.mean_abs_error_rad = r.max_abs_error_rad = Eigen::VectorXd::Zero(n);
  r.worst_sample.assign(static_cast<std::size_t>(n), 0);
  for (int k = 0; k + 1 < N; ++k) {
    for (int q = 0; q < n; ++q) rig.emulator().setLoadTorque(q, pw.dyn.tau[static_cast<std::size_t>(k)][q]);
    commandFor(k + 1 + lead);  // CSP: the angle for the next SYNC; IP: `lead` set-points further
    motors->write(cmd);
    motors->read(s);  // the state at t_{k+1}
    const Eigen::VectorXd e = (s.q - plan.q[static_cast<std::size_t>(k + 1)]).cwiseAbs();
    r.mean_abs_error_rad += e;
    for (int q = 0; q < n; ++q)
      if (e[q] > r.max_abs_error_rad[q]) {
        r.max_abs_error_rad[q] = e[q];
        r.worst_sample[static_cast<std::size_t>(q)] = k + 1;
      }
    ++r.samples;
    for (std::uint32_t f : s.fault) r.faults |= f != hw::kFaultNone;
  }
  r.mean_abs_error_rad /= r.samples;
  for (int q = 0; q < n; ++q) {
    const NodeSnapshot snap = rig.emulator().snapshot(q);
    r.ip_underflows += static_cast<int>(snap.counters.ip_underflows);
    r.ip_overflows += static_cast<int>(snap.counters.ip_overflows);
  }
  EXPECT_FALSE(motors->safeStopped()) << motors->alarmText();
  if (motors->safeStopped())
    for (int b = 0; b < motors->numBuses(); ++b) {
      const HubStats h = rig.hubStats(b);
      const MasterStats& ms = motors->master(b).stats();
      const NodeSnapshot ns = rig.emulator().snapshot(config.buses[static_cast<std::size_t>(b)].joints[0].q_index);
      std::printf("bus %d: hub %llu frames, %llu deferred, %llu dropped; master cycles %llu, heartbeats %llu, lockstep timeouts %llu, queue full %llu, tx %llu; node 1 t %.3f s, syncs %llu, hb %llu, fault %d\n",
                  b, (unsigned long long)h.frames, (unsigned long long)h.deferred, (unsigned long long)h.dropped, (unsigned long long)ms.cycles,
                  (unsigned long long)ms.heartbeats, (unsigned long long)ms.lockstep_timeouts, (unsigned long long)ms.send_queue_full,
                  (unsigned long long)ms.tx_frames, ns.t_s, (unsigned long long)ns.counters.syncs, (unsigned long long)ns.counters.heartbeats, static_cast<int>(ns.fault));
    }
  return r;
}

void print(const char* title, const Tracking& r) {
  const Model& m = test::smallModel();
  const PlannedWalk& pw = smallFlatWalk();
  std::printf("%s: %d samples (5 ms)\n  %-18s %10s %10s %8s %14s %12s\n", title, r.samples, "joint", "mean [deg]", "max [deg]", "at [s]", "|q_dot| [rad/s]",
              "|tau| [N m]");
  for (int q = 0; q < r.mean_abs_error_rad.size(); ++q) {
    const int k = std::max(1, r.worst_sample[static_cast<std::size_t>(q)]);
    const double v = (pw.walk.plan.q[static_cast<std::size_t>(k)][q] - pw.walk.plan.q[static_cast<std::size_t>(k - 1)][q]) / pw.walk.plan.dt_s;
    std::printf("  %-18s %10.3f %10.3f %8.3f %14.3f %12.3f\n", m.bodies[static_cast<std::size_t>(Model::bodyOfQ(q))].joint_name.c_str(), r.mean_abs_error_rad[q] * 180 / M_PI,
                r.max_abs_error_rad[q] * 180 / M_PI, pw.walk.plan.t_s[static_cast<std::size_t>(k)], std::abs(v), std::abs(pw.dyn.tau[static_cast<std::size_t>(k)][q]));
  }
  std::printf("  legs mean %.3f deg, all joints mean %.3f deg\n", r.mean_abs_error_rad.head(12).mean() * 180 / M_PI, r.mean_abs_error_rad.mean() * 180 / M_PI);
}

TEST(CanTracking, SmallFlatWalkInCyclicSynchronousPosition) {
  const Tracking r = replay(test::smallConfig(), false, 0);
  print("CSP, PID only (as Table 7-4)", r);
  EXPECT_FALSE(r.faults);
  EXPECT_GT(r.samples, 1000);
  // Table 7-4 (robot on the ground): 0.04 .. 0.34 degrees per joint; the same order here.
  EXPECT_LT(r.mean_abs_error_rad.maxCoeff() * 180 / M_PI, 0.5);
}

TEST(CanTracking, FeedForwardTorqueReducesTheError) {
  const Tracking pid = replay(test::smallConfig(), false, 0);
  const Tracking ff = replay(test::smallConfig(), true, 0);
  print("CSP, PID + feed-forward torque of the plan", ff);
  EXPECT_LT(ff.mean_abs_error_rad.head(12).mean(), pid.mean_abs_error_rad.head(12).mean());
}

TEST(CanTracking, InterpolatedPositionWithTheFifoOfFourSetpoints) {
  CanConfig c = test::smallConfig();
  c.mode = DriveMode::InterpolatedPosition;
  const Tracking r = replay(c, false, 3);
  print("IP, 3 set-points ahead in the 0x60C4 FIFO (size 4)", r);
  EXPECT_EQ(r.ip_underflows, 0);
  EXPECT_EQ(r.ip_overflows, 0);
  EXPECT_FALSE(r.faults);
  EXPECT_LT(r.mean_abs_error_rad.maxCoeff() * 180 / M_PI, 0.5);
}

}  // namespace
}  // namespace walk::can
