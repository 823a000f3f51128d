// Swing-foot trajectories: end poses, zero velocity at lift-off and touch-down, terrain clearance,
// landing orientation on slopes, velocities consistent with the positions.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gait_test_helpers.hpp"
#include "walk/gait/foot_pose.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/gait/swing_trajectory.hpp"

using namespace walk;
using namespace walk::gait;
using namespace walk::gait::test;

namespace {

struct Swing {
  Side side;
  SwingTrajectory trajectory;
  Pose X_start, X_end;
  double swing_height;
};

std::vector<Swing> swingsOf(const FootstepPlan& plan, const GaitLimits& L) {
  const Footholds f = resolveFootholds(plan, initialFeet(plan, L));
  std::vector<Swing> out;
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const Side s = plan.steps[i].side;
    const Pose& X0 = f[i][static_cast<std::size_t>(index(s))];
    const Pose& X1 = f[i + 1][static_cast<std::size_t>(index(s))];
    const StepTiming t = plan.timing(i);
    const double top = swingTopHeight(plan.terrain, L, s, X0, X1, t.swing_height_m);
    out.push_back({s, SwingTrajectory(X0, X1, t.step_time_s - t.dsp_time_s, top), X0, X1, t.swing_height_m});
  }
  return out;
}

// Lowest clearance of the foot rectangle's corners and centre above the terrain at time t.
double clearance(const terrain::Terrain& T, const GaitLimits& L, Side side, const Pose& X) {
  const Eigen::Vector2d lo = L.footMin(side), hi = L.footMax(side);
  double c = INFINITY;
  for (const Eigen::Vector3d& q : {Eigen::Vector3d(hi.x(), hi.y(), 0), Eigen::Vector3d(hi.x(), lo.y(), 0),
                                   Eigen::Vector3d(lo.x(), lo.y(), 0), Eigen::Vector3d(lo.x(), hi.y(), 0),
                                   Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0, 0)}) {
    const Eigen::Vector3d p = X * q;
    c = std::min(c, p.z() - T.groundHeight(p.x(), p.y()));
  }
  return c;
}

}  // namespace

TEST(SwingTrajectory, StartsAndEndsAtTheFootholdsAtRest) {
  const FootstepPlan plan = loadFootstepPlan(scenarioPath("small_turn_90.yaml"));
  for (const Swing& s : swingsOf(plan, smallLimits())) {
    const auto a = s.trajectory.at(0.0), b = s.trajectory.at(s.trajectory.duration());
    EXPECT_LT((a.X_WSole.p - s.X_start.p).norm(), 1e-12);
    EXPECT_LT((b.X_WSole.p - s.X_end.p).norm(), 1e-12);
    EXPECT_LT((b.X_WSole.R - s.X_end.R).norm(), 1e-9);
    EXPECT_LT(a.v_WSole.norm() + a.w_WSole.norm(), 1e-12);
    EXPECT_LT(b.v_WSole.norm() + b.w_WSole.norm(), 1e-12);
    // Still nearly at rest 1 % into the swing (9th-degree: velocity ~ tau^4).
    const auto c = s.trajectory.at(0.01 * s.trajectory.duration());
    EXPECT_LT(c.v_WSole.norm(), 1e-4);
  }
}

TEST(SwingTrajectory, VelocitiesMatchFiniteDifferences) {
  const FootstepPlan plan = loadFootstepPlan(scenarioPath("small_slope_10deg.yaml"));
  const double h = 1e-6;
  for (const Swing& s : swingsOf(plan, smallLimits())) {
    for (double u = 0.05; u < 1.0; u += 0.1) {
      const double t = u * s.trajectory.duration();
      const auto a = s.trajectory.at(t - h), b = s.trajectory.at(t + h), m = s.trajectory.at(t);
      const Eigen::Vector3d v_fd = (b.X_WSole.p - a.X_WSole.p) / (2 * h);
      EXPECT_LT((v_fd - m.v_WSole).norm(), 1e-5);
      const Eigen::Vector3d w_fd = rotationError(b.X_WSole.R, a.X_WSole.R) / (2 * h);
      EXPECT_LT((w_fd - m.w_WSole).norm(), 1e-5);
    }
  }
}

TEST(SwingTrajectory, RisesToTheSwingHeightOnFlatGround) {
  const FootstepPlan plan = loadFootstepPlan(scenarioPath("small_flat_10.yaml"));
  for (const Swing& s : swingsOf(plan, smallLimits())) {
    EXPECT_NEAR(s.trajectory.topHeight(), s.swing_height, 1e-12);
    EXPECT_NEAR(s.trajectory.at(0.5 * s.trajectory.duration()).X_WSole.p.z(), s.swing_height, 1e-12);
  }
}

TEST(SwingTrajectory, ClearsTheStairsAlongThePath) {
  for (const char* file : {"small_stairs.yaml", "adult_stairs.yaml", "adult_overhead_block.yaml"}) {
    SCOPED_TRACE(file);
    const FootstepPlan plan = loadFootstepPlan(scenarioPath(file));
    const GaitLimits& L = plan.robot == "small" ? smallLimits() : adultLimits();
    int index_step = 0;
    for (const Swing& s : swingsOf(plan, L)) {
      SCOPED_TRACE(index_step++);
      // Over the interior of the swing the whole sole stays strictly above the terrain.
      double lowest = INFINITY;
      for (double u = 0.02; u <= 0.98; u += 0.005) {
        lowest = std::min(lowest, clearance(plan.terrain, L, s.side, s.trajectory.at(u * s.trajectory.duration()).X_WSole));
      }
      EXPECT_GT(lowest, 0.0);
      // At mid-swing the foot is the swing height above the highest ground under its path.
      const double mid = clearance(plan.terrain, L, s.side, s.trajectory.at(0.5 * s.trajectory.duration()).X_WSole);
      EXPECT_GE(mid, s.swing_height - 1e-9);
    }
  }
}

TEST(SwingTrajectory, LandingOrientationFollowsTheSlope) {
  const FootstepPlan plan = loadFootstepPlan(scenarioPath("small_slope_10deg.yaml"));
  const double slope = 10.0 * std::numbers::pi / 180.0;
  int on_slope = 0;
  for (const Swing& s : swingsOf(plan, smallLimits())) {
    const Pose X = s.trajectory.at(s.trajectory.duration()).X_WSole;
    const Eigen::Vector3d n = plan.terrain.surfaceNormal(X.p.x(), X.p.y(), X.p.z() + 1e-3);
    EXPECT_LT((X.R.col(2) - n).norm(), 1e-9);
    if (std::abs(std::acos(X.R(2, 2)) - slope) < 1e-9) ++on_slope;
  }
  EXPECT_EQ(on_slope, 6);  // the steps at x = 0.20 ... 0.45 land on the ramp
}
