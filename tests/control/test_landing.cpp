// Landing on footholds in the closed loop (issue 5, scenarios small_stairs_mass_error and
// small_second_sim, docs/CONTROL.md "Landing at edges and heading drift"):
//  - the closed-loop gait's step-down swings descend only once the foot, lagging its target by
//    SwingOptions::edge_lag_s x its velocity, is past the higher tread's edge;
//  - the landing drift correction's heading part: a robot turned from its plan (the IMU says so)
//    steps onto its footholds in the world and turns its pelvis back to the planned heading.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "control_test_helpers.hpp"
#include "walk/gait/terrain_gait_options.hpp"

namespace walk::control::test {
namespace {

// Smallest height of the foot rectangle (5 x 3 points) above the terrain higher than the landing
// sole, over the second half of every SSP (the descent; the first half lifts off the higher tread
// at a step down), with the sole moved back by lag_s x its velocity.
double minEdgeClearance(const gait::GaitTrajectory& g, const gait::GaitLimits& L, const terrain::Terrain& t,
                        double lag_s, int* worst_step) {
  double worst = 1.0;
  for (const gait::GaitSample& s : g.samples) {
    if (s.phase != gait::SupportPhase::ssp || s.phase_progress < 0.5) continue;
    const Side sw = otherSide(s.stance);
    const Pose& X = s.sole(sw);
    const Eigen::Vector3d v = sw == Side::Left ? s.v_WLeftSole : s.v_WRightSole;
    const double z_land = g.footholds[static_cast<std::size_t>(s.step + 1)][static_cast<std::size_t>(index(sw))].p.z();
    const Eigen::Vector2d lo = L.footMin(sw), hi = L.footMax(sw);
    for (int ix = 0; ix < 5; ++ix) {
      for (int iy = 0; iy < 3; ++iy) {
        const Eigen::Vector3d q(lo.x() + (hi.x() - lo.x()) * ix / 4.0, lo.y() + (hi.y() - lo.y()) * iy / 2.0, 0.0);
        Eigen::Vector3d p = X * q;
        p.head<2>() -= lag_s * v.head<2>();
        const double h = t.groundHeight(p.x(), p.y());
        if (h > z_land + 1e-3 && p.z() - h < worst) {
          worst = p.z() - h;
          *worst_step = s.step;
        }
      }
    }
  }
  return worst;
}

TEST(ClosedLoopGait, StepDownSwingsClearTheTreadEdgeWhenTheFootLags) {
  const Model& model = walk::test::smallRobot();
  const gait::GaitLimits L = gait::gaitLimitsFromModel(model);
  const gait::FootstepPlan plan = gait::loadFootstepPlan(planPath("small_stairs.yaml"));
  gait::GaitOptions o = gait::closedLoopGaitOptions("small");
  ASSERT_GT(o.swing.edge_lag_s, 0.0);
  const gait::GaitTrajectory with = gait::GaitGenerator(L, o).generate(plan);
  o.swing.edge_lag_s = 0.0;
  const gait::GaitTrajectory without = gait::GaitGenerator(L, o).generate(plan);
  int step_with = -1, step_without = -1;
  // The foot 40 ms behind its target (what the servos of small_stairs showed at the step down).
  const double c_with = minEdgeClearance(with, L, plan.terrain, 0.04, &step_with);
  const double c_without = minEdgeClearance(without, L, plan.terrain, 0.04, &step_without);
  std::printf("lagged heel over the higher tread: with the edge lag %.1f mm (step %d), without %.1f mm (step %d)\n",
              c_with * 1e3, step_with, c_without * 1e3, step_without);
  EXPECT_GE(c_with, 0.9 * 0.005);  // edge_clearance_m (checked on a coarser grid in the generator)
  EXPECT_LT(c_without, 0.0);       // the old descent: the lagged heel is inside the tread's edge
}

// Fastest downward speed of a swing sole over the gait (the step downs' descents).
double maxDescentSpeed(const gait::GaitTrajectory& g) {
  double v = 0.0;
  for (const gait::GaitSample& s : g.samples)
    for (Side side : {Side::Left, Side::Right}) v = std::max(v, -(side == Side::Left ? s.v_WLeftSole : s.v_WRightSole).z());
  return v;
}

TEST(ClosedLoopGait, StepDownSwingsMoveOverTheEdgeEarlierAndDescendSlower) {
  const Model& model = walk::test::smallRobot();
  const gait::GaitLimits L = gait::gaitLimitsFromModel(model);
  const gait::FootstepPlan plan = gait::loadFootstepPlan(planPath("small_stairs.yaml"));
  gait::GaitOptions o = gait::closedLoopGaitOptions("small");
  ASSERT_LT(o.swing.min_horizontal_end_fraction, 1.0);
  const gait::GaitTrajectory earlier = gait::GaitGenerator(L, o).generate(plan);
  o.swing.min_horizontal_end_fraction = 1.0;
  const gait::GaitTrajectory whole = gait::GaitGenerator(L, o).generate(plan);
  const double v_earlier = maxDescentSpeed(earlier), v_whole = maxDescentSpeed(whole);
  int step = -1;
  const double c = minEdgeClearance(earlier, L, plan.terrain, 0.04, &step);
  std::printf("fastest descent: horizontal motion ending early %.3f m/s, over the whole SSP %.3f m/s; lagged heel "
              "over the higher tread %.1f mm (step %d)\n", v_earlier, v_whole, c * 1e3, step);
  EXPECT_LT(v_earlier, 0.8 * v_whole);
  EXPECT_GE(c, 0.9 * 0.005);  // the lagged heel still clears the edge
}

TEST(ClosedLoopGait, TheEdgeLagLeavesSwingsWithoutAStepDownUnchanged) {
  const Model& model = walk::test::smallRobot();
  const gait::GaitLimits L = gait::gaitLimitsFromModel(model);
  const gait::FootstepPlan plan = gait::loadFootstepPlan(planPath("small_flat_10.yaml"));
  gait::GaitOptions o = gait::closedLoopGaitOptions("small");
  const gait::GaitTrajectory with = gait::GaitGenerator(L, o).generate(plan);
  o.swing.edge_lag_s = 0.0;
  const gait::GaitTrajectory without = gait::GaitGenerator(L, o).generate(plan);
  ASSERT_EQ(with.samples.size(), without.samples.size());
  double diff = 0.0;
  for (std::size_t k = 0; k < with.samples.size(); ++k)
    for (Side s : {Side::Left, Side::Right})
      diff = std::max(diff, (with.samples[k].sole(s).p - without.samples[k].sole(s).p).norm());
  EXPECT_EQ(diff, 0.0);
}

// A kinematic robot (the joints follow the command exactly) that stands turned by `yaw_rad` from
// its plan: the IMU reports the pelvis orientation of the truth, in which each stance sole stays
// where it is and a new stance sole is where the swing put it.
struct TurnedWalk {
  double final_sole_error_m[2] = {0.0, 0.0};  // horizontal, world, vs the final footholds
  double final_pelvis_yaw_rad = 0.0;
  bool finished = false;
};

TurnedWalk walkTurned(double yaw_rad, bool yaw_correction) {
  const Model& model = walk::test::smallRobot();
  const gait::FootstepPlan plan = gait::loadFootstepPlan(planPath("small_flat_10.yaml"));
  const gait::GaitTrajectory gait = gait::GaitGenerator(gait::gaitLimitsFromModel(model)).generate(plan);
  ControllerOptions o;
  o.stabiliser = false;
  o.zmp_feedback = false;
  o.landing_drift_correction = 1;
  o.landing_yaw_correction = yaw_correction;
  WalkingController controller(model, o);
  const Eigen::VectorXd q0 = WalkingController::initialPosture(model, gait, o);
  controller.start(gait, q0);
  hw::JointState state(model.nq());
  hw::JointCommand command(model.nq());
  sim::SensorReadings sensors;
  state.q = q0;
  const int imu = model.frameIndex("imu");
  KinematicsData kin(model);
  Side stance = gait.samples[0].stance;
  Pose X_real = gait.samples[0].sole(stance);
  X_real.R = axisAngle(Eigen::Vector3d::UnitZ(), yaw_rad) * X_real.R;
  while (controller.running()) {
    const gait::GaitSample& s = gait.samples[static_cast<std::size_t>(controller.cycle())];
    forwardKinematicsFixedFoot(model, state.q, stance, X_real, kin);
    if (s.stance != stance) {  // the weight moves to the other foot: it stays where it stands
      X_real = kin.X_WF[model.legs[index(s.stance)].sole_frame];
      stance = s.stance;
      forwardKinematicsFixedFoot(model, state.q, stance, X_real, kin);
    }
    sensors.R_WImu = imu >= 0 ? kin.X_WF[imu].R : kin.X_WB[0].R;
    controller.update(state, sensors, command);
    state.q = command.q_target;
  }
  TurnedWalk out;
  out.finished = controller.finished();
  forwardKinematicsFixedFoot(model, state.q, stance, X_real, kin);
  for (Side side : {Side::Left, Side::Right}) {
    const Pose& F = gait.footholds.back()[static_cast<std::size_t>(index(side))];
    out.final_sole_error_m[index(side)] = (kin.X_WF[model.legs[index(side)].sole_frame].p - F.p).head<2>().norm();
  }
  out.final_pelvis_yaw_rad = std::atan2(kin.X_WB[0].R(1, 0), kin.X_WB[0].R(0, 0));
  return out;
}

TEST(LandingDriftCorrection, ARobotTurnedFromItsPlanStepsOntoItsFootholdsInTheWorld) {
  const double yaw = 0.05;
  const TurnedWalk with = walkTurned(yaw, true), without = walkTurned(yaw, false);
  std::printf("turned by %.2f rad: final soles L / R %.1f / %.1f mm, pelvis yaw %.4f rad (without the heading "
              "correction: %.1f / %.1f mm, %.4f rad)\n",
              yaw, with.final_sole_error_m[0] * 1e3, with.final_sole_error_m[1] * 1e3, with.final_pelvis_yaw_rad,
              without.final_sole_error_m[0] * 1e3, without.final_sole_error_m[1] * 1e3, without.final_pelvis_yaw_rad);
  ASSERT_TRUE(with.finished);
  ASSERT_TRUE(without.finished);
  for (int i = 0; i < 2; ++i) {
    EXPECT_LT(with.final_sole_error_m[i], 0.003);
    EXPECT_GT(without.final_sole_error_m[i], 3.0 * with.final_sole_error_m[i]);
  }
  EXPECT_LT(std::abs(with.final_pelvis_yaw_rad), 0.2 * yaw);
  EXPECT_GT(std::abs(without.final_pelvis_yaw_rad), 0.8 * yaw);
}

}  // namespace
}  // namespace walk::control::test
