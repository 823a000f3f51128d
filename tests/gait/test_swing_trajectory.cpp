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
  EXPECT_EQ(on_slope, 7);  // the steps at x = 0.20 ... 0.49 land on the ramp
}

// Toe-off: the sole pitches heel-up about its toe line; the toe line follows the flat sole's toe
// path, every other point of the sole is at or above the flat sole's, the pose is flat again at
// end_fraction, and the velocities match the positions.
TEST(SwingTrajectory, ToeOffPivotsAboutTheToeLine) {
  const GaitLimits& L = smallLimits();
  Pose X0, X1;
  X0.p = Eigen::Vector3d(0.10, 0.04, 0.0);
  X1.p = Eigen::Vector3d(0.22, 0.04, 0.03);
  ToeOff toe;
  toe.toe_x_m = L.foot_max_S.x();
  toe.start_pitch_rad = 0.3;
  toe.pitch_rad = 0.45;
  const SwingTrajectory flat(X0, X1, 0.55, 0.045), pitched(X0, X1, 0.55, 0.045, {}, toe);
  const double T = flat.duration(), h = 1e-6;
  EXPECT_NEAR(pitched.toeOffPitch(0.0), 0.3, 1e-12);
  EXPECT_NEAR(pitched.toeOffPitch(0.25 * T), 0.45, 1e-12);
  EXPECT_EQ(pitched.toeOffPitch(0.6 * T), 0.0);
  for (double u = 0.0; u <= 1.0; u += 0.01) {
    const auto a = flat.at(u * T), b = pitched.at(u * T);
    const Eigen::Vector3d toe_S(toe.toe_x_m, 0.0, 0.0);
    EXPECT_LT((a.X_WSole * toe_S - b.X_WSole * toe_S).norm(), 1e-12) << u;
    for (const double x : {L.foot_min_S.x(), 0.0, 0.5 * toe.toe_x_m})
      EXPECT_GE((b.X_WSole * Eigen::Vector3d(x, 0, 0)).z(), (a.X_WSole * Eigen::Vector3d(x, 0, 0)).z() - 1e-12) << u;
    if (u >= 0.6) {
      EXPECT_LT((a.X_WSole.R - b.X_WSole.R).norm() + (a.X_WSole.p - b.X_WSole.p).norm(), 1e-12) << u;
    }
    if (u > 0.01 && u < 0.99) {
      const double t = u * T;
      const auto m = pitched.at(t - h), p = pitched.at(t + h);
      EXPECT_LT(((p.X_WSole.p - m.X_WSole.p) / (2 * h) - b.v_WSole).norm(), 1e-5) << u;
      EXPECT_LT((rotationError(p.X_WSole.R, m.X_WSole.R) / (2 * h) - b.w_WSole).norm(), 1e-5) << u;
    }
  }
  // The DSP's heel lift ends where the swing starts.
  const Pose lifted = heelLiftPose(X0, 0.3, toe.toe_x_m);
  EXPECT_LT((lifted.p - pitched.at(0.0).X_WSole.p).norm(), 1e-12);
  EXPECT_LT((lifted.R - pitched.at(0.0).X_WSole.R).norm(), 1e-12);
  EXPECT_THROW(SwingTrajectory(X0, X1, 0.55, 0.045, {}, ToeOff{0.5, 0.3, 0.06, 0.25, 0.6}), std::invalid_argument);
}

// On a ramp the slope-following swing (SwingOptions::follow_slope) keeps the foot clear of the
// surface by the swing height at its top, and rises far less than the plateau above the ramp's
// highest point; on flat ground it is the same trajectory as the plateau one.
TEST(SwingTrajectory, FollowsTheSlopeLineOnARampAndClearsIt) {
  const GaitLimits& L = smallLimits();
  const FootstepPlan plan = loadFootstepPlan(scenarioPath("small_slope_10deg.yaml"));
  const Footholds f = resolveFootholds(plan, initialFeet(plan, L));
  SwingOptions follow;
  follow.follow_slope = true;
  int on_ramp = 0;
  for (std::size_t i = 0; i < plan.steps.size(); ++i) {
    const Side s = plan.steps[i].side;
    const Pose& X0 = f[i][static_cast<std::size_t>(index(s))];
    const Pose& X1 = f[i + 1][static_cast<std::size_t>(index(s))];
    const StepTiming t = plan.timing(i);
    const double T = t.step_time_s - t.dsp_time_s;
    const double plateau = swingTopHeight(plan.terrain, L, s, X0, X1, t.swing_height_m);
    const SwingTrajectory flat_top(X0, X1, T, plateau);
    if (!swingFollowsSlope(X0, X1, follow)) {
      const SwingTrajectory same(X0, X1, T, plateau, follow);
      for (int k = 0; k <= 50; ++k) EXPECT_LT((same.at(k * T / 50).X_WSole.p - flat_top.at(k * T / 50).X_WSole.p).norm(), 1e-12);
      continue;
    }
    ++on_ramp;
    const double H = swingLiftAboveLine(plan.terrain, L, s, X0, X1, t.swing_height_m, follow);
    EXPECT_GE(H, t.swing_height_m);
    const SwingTrajectory sw(X0, X1, T, H, follow);
    EXPECT_TRUE(sw.followsSlope());
    EXPECT_LT((sw.at(0.0).X_WSole.p - X0.p).norm(), 1e-12);
    EXPECT_LT((sw.at(T).X_WSole.p - X1.p).norm(), 1e-12);
    double highest = -INFINITY, highest_plateau = -INFINITY;
    for (int k = 0; k <= 200; ++k) {
      const double tk = k * T / 200, tau = tk / T;
      const auto st = sw.at(tk);
      highest = std::max(highest, st.X_WSole.p.z());
      highest_plateau = std::max(highest_plateau, flat_top.at(tk).X_WSole.p.z());
      const double c = clearance(plan.terrain, L, s, st.X_WSole);
      // Never into the ramp (the plan's z values are rounded to 0.1 mm: its soles are up to
      // 0.03 mm inside the surface, which the swing reaches at touch-down).
      EXPECT_GT(c, -5e-5) << "step " << i << " t " << tk;
      // At the top: the swing height, to 0.1 mm (the lift is taken on samples of the path; at the
      // ramp's top edge the measured shortfall is 0.04 mm).
      if (tau >= follow.rise_fraction && tau <= 1.0 - follow.rise_fraction) {
        EXPECT_GE(c, t.swing_height_m - 1e-4) << "step " << i << " t " << tk;
      }
      // Velocity consistent with the position (central difference).
      if (k > 0 && k < 200) {
        const double h = 1e-6;
        const Eigen::Vector3d v = (sw.at(tk + h).X_WSole.p - sw.at(tk - h).X_WSole.p) / (2 * h);
        EXPECT_LT((v - st.v_WSole).norm(), 1e-5) << "step " << i << " t " << tk;
      }
    }
    EXPECT_LT(highest, highest_plateau - 1e-3) << "step " << i;
  }
  EXPECT_GE(on_ramp, 3);
}
