// The planned motion window (planned_motion.hpp) and the controller's handling of IK misses:
// start() solves no whole walk, the window is filled a bounded number of samples per cycle, its
// torques and multibody ZMP match the offline walk planner's, and a cycle whose IK cannot reach a
// target holds the best posture and is reported instead of stopping the walk.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "control_test_helpers.hpp"
#include "walk/control/planned_motion.hpp"
#include "walk/control/planned_torques.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/kinematics/global_jacobian.hpp"

namespace walk::control::test {
namespace {

gait::GaitTrajectory smallFlatGait(const Model& model) {
  const gait::FootstepPlan plan = gait::loadFootstepPlan(planPath("small_flat_10.yaml"));
  return gait::GaitGenerator(gait::gaitLimitsFromModel(model)).generate(plan);
}

// The walk planner's options as the controller uses them for the small robot (hands on).
gait::WalkPlannerOptions smallPlannerOptions() {
  gait::WalkPlannerOptions p;
  p.limb_frames = {"l_hand", "r_hand"};
  p.ik.momentum_tolerance = 2e-2;
  return p;
}

// Without hand tasks (the planner takes their offsets from its crouched first guess, the
// controller from the posture it starts in), the same IK of the same samples from the planner's
// first posture.
TEST(PlannedMotion, MatchesTheOfflineWalkPlannerTorquesAndMultibodyZmp) {
  const Model& model = walk::test::smallRobot();
  const gait::GaitLimits limits = gait::gaitLimitsFromModel(model);
  gait::GaitTrajectory gait = smallFlatGait(model);
  gait.samples.resize(400);  // initial DSP and the first two steps
  gait::WalkPlannerOptions po = smallPlannerOptions();
  po.limb_frames.clear();
  const gait::WalkPlan plan = gait::WalkPlanner(model, po).plan(gait);
  ASSERT_TRUE(plan.success) << plan.message;
  std::vector<Eigen::Vector3d> p_mb;
  const std::vector<Eigen::VectorXd> tau = plannedTorques(model, limits, gait, plan.q, &p_mb);

  TaskSet tasks = makeBipedTaskSet(model, po.limb_frames);
  PlannedMotion pm(model, limits, tasks, po.ik, 0, static_cast<int>(tasks.tasks.size()) - 1, {.window_samples = 500});
  pm.begin(gait, plan.q[0], {});
  while (pm.readyThrough() < 399) ASSERT_GT(pm.advance(399, 8), 0);
  double tau_err = 0.0, tau_max = 0.0, zmp_err = 0.0;
  int worst = 0;
  for (int k = 0; k < 400; ++k) {
    const double e = (pm.torque(k) - tau[k]).cwiseAbs().maxCoeff();
    if (e > tau_err) worst = k;
    tau_err = std::max(tau_err, e);
    tau_max = std::max(tau_max, tau[k].cwiseAbs().maxCoeff());
    zmp_err = std::max(zmp_err, (pm.multibodyZmp(k) - p_mb[k]).head<2>().norm());
  }
  std::printf("planned motion vs WalkPlanner over 400 samples: max |tau diff| %.4f N m at sample %d (max |tau| %.3f N m), "
              "max |multibody ZMP diff| %.3f mm, IK misses %d\n",
              tau_err, worst, tau_max, zmp_err * 1e3, pm.failures());
  EXPECT_LT(tau_err, 0.02 * tau_max);
  EXPECT_LT(zmp_err, 1e-3);
  EXPECT_EQ(pm.failures(), 0) << pm.failureText();
}

TEST(PlannedMotion, AdvanceSolvesAtMostTheAskedSamplesAndDoesNotAllocate) {
  const Model& model = walk::test::smallRobot();
  const gait::GaitLimits limits = gait::gaitLimitsFromModel(model);
  const gait::GaitTrajectory gait = smallFlatGait(model);
  const gait::WalkPlannerOptions po = smallPlannerOptions();
  TaskSet tasks = makeBipedTaskSet(model, po.limb_frames);
  PlannedMotion pm(model, limits, tasks, po.ik, 2, static_cast<int>(tasks.tasks.size()) - 1, {.window_samples = 202});
  const Eigen::VectorXd q0 = WalkingController::initialPosture(model, gait);
  pm.begin(gait, q0, {Eigen::Vector3d(0.0, 0.08, 0.0), Eigen::Vector3d(0.0, -0.08, 0.0)});
  EXPECT_EQ(pm.readyThrough(), -1);  // sample 0 needs the postures of 1 and 2
  EXPECT_EQ(pm.advance(1, 8), 2);
  EXPECT_EQ(pm.readyThrough(), 1);
  long allocations = 0;
  int solves = 0;
  for (int k = 0; k < 300; ++k)  // 300 cycles of a controller: through k + 1 + 200, 8 per cycle
    allocations += walk::test::allocationsDuring([&] {
      const int s = pm.advance(std::min(pm.samples() - 1, k + 1 + 200), 8);
      EXPECT_LE(s, 8);
      solves += s;
    });
  EXPECT_EQ(allocations, 0);
  EXPECT_EQ(pm.readyThrough(), 300 + 200);
  EXPECT_EQ(solves, 499);  // samples 3 .. 501 (sample 500's differences need 501)
}

// The controller without Bullet: joints follow the command exactly, no F/T (stabiliser off).
struct BenchRig {
  explicit BenchRig(const gait::GaitTrajectory& g, ControllerOptions o = {})
      : model(walk::test::smallRobot()), gait(g), controller(model, o), state(model.nq()), command(model.nq()) {
    const Eigen::VectorXd q0 = WalkingController::initialPosture(model, gait, o);
    controller.start(gait, q0);
    state.q = q0;
  }
  void cycle() {
    controller.update(state, sensors, command);
    state.q = command.q_target;
    state.q_dot = command.q_dot_target;
  }
  const Model& model;
  gait::GaitTrajectory gait;
  WalkingController controller;
  hw::JointState state;
  hw::JointCommand command;
  sim::SensorReadings sensors;
};

ControllerOptions kinematicOptions() {
  ControllerOptions o;
  o.stabiliser = false;
  o.zmp_feedback = false;
  return o;
}

TEST(WalkingController, StartSolvesOnlyTheFirstSamplesAndUpdateFillsTheWindow) {
  const Model& model = walk::test::smallRobot();
  BenchRig rig(smallFlatGait(model), kinematicOptions());
  const int window = static_cast<int>(std::lround(rig.controller.options().planned_motion_window_s / 0.005));
  const int per_cycle = rig.controller.options().planned_motion_samples_per_cycle;
  rig.cycle();
  // After start (samples 0, 1 ready) and one cycle: per_cycle more, not the walk.
  EXPECT_EQ(rig.controller.lastRecord().planned_motion_ahead, per_cycle);
  for (int i = 0; i < 60; ++i) rig.cycle();
  EXPECT_EQ(rig.controller.lastRecord().planned_motion_ahead, window);
  EXPECT_TRUE(rig.controller.running()) << rig.controller.error();
  EXPECT_EQ(rig.controller.ikFailures(), 0) << rig.controller.ikFailureText();
}

// Swing-foot targets 0.3 m beside the walk for `samples` samples from sample 500 (mid-swing).
gait::GaitTrajectory withUnreachableSwing(const Model& model, int samples) {
  gait::GaitTrajectory g = smallFlatGait(model);
  for (int k = 500; k < 500 + samples; ++k) {
    gait::GaitSample& s = g.samples[static_cast<std::size_t>(k)];
    Pose& swing = s.stance == Side::Left ? s.X_WRightSole : s.X_WLeftSole;
    swing.p.y() += s.stance == Side::Left ? -0.3 : 0.3;
  }
  return g;
}

TEST(WalkingController, AnUnreachableTargetHoldsTheBestPostureAndIsReported) {
  const Model& model = walk::test::smallRobot();
  BenchRig rig(withUnreachableSwing(model, 10), kinematicOptions());
  int failed_cycles = 0;
  while (rig.controller.running()) {
    ASSERT_NO_THROW(rig.cycle());
    if (rig.controller.lastRecord().ik_failed) {
      ++failed_cycles;
      for (int i = 0; i < model.nq(); ++i) {  // the held posture is inside the joint limits
        const JointLimits& lim = model.bodies[Model::bodyOfQ(i)].limits;
        EXPECT_GE(rig.command.q_target(i), lim.q_min_rad - 1e-9);
        EXPECT_LE(rig.command.q_target(i), lim.q_max_rad + 1e-9);
      }
    }
  }
  std::printf("10 unreachable samples: %d IK misses, first: %s; planned motion misses %d, first: %s\n",
              rig.controller.ikFailures(), rig.controller.ikFailureText(), rig.controller.plannedMotionFailures(),
              rig.controller.plannedMotionFailureText());
  EXPECT_TRUE(rig.controller.finished()) << rig.controller.error();
  EXPECT_FALSE(rig.controller.failed());
  EXPECT_GE(failed_cycles, 5);
  EXPECT_EQ(rig.controller.ikFailures(), failed_cycles);
  EXPECT_NE(std::strstr(rig.controller.ikFailureText(), "swing foot pose"), nullptr) << rig.controller.ikFailureText();
  EXPECT_GT(rig.controller.plannedMotionFailures(), 0);
  EXPECT_NE(std::strstr(rig.controller.plannedMotionFailureText(), "sample 50"), nullptr)
      << rig.controller.plannedMotionFailureText();
}

TEST(WalkingController, AnUnreachableStretchLongerThanTheLimitStopsTheWalkWithAReason) {
  const Model& model = walk::test::smallRobot();
  ControllerOptions o = kinematicOptions();
  o.max_ik_failure_cycles = 20;
  BenchRig rig(withUnreachableSwing(model, 60), o);
  while (rig.controller.running()) ASSERT_NO_THROW(rig.cycle());
  EXPECT_TRUE(rig.controller.failed());
  EXPECT_NE(rig.controller.error().find("21 cycles in a row"), std::string::npos) << rig.controller.error();
  // A stopped controller holds its last command.
  const Eigen::VectorXd held = rig.command.q_target;
  rig.cycle();
  EXPECT_TRUE(rig.command.q_target.isApprox(held));
}

}  // namespace
}  // namespace walk::control::test
