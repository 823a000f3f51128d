// The multibody ZMP filter (zmp_dynamics_filter.hpp) and the LQSI re-plan it uses
// (GaitGenerator::replanHorizontalCog).
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include "walk/gait/zmp_dynamics_filter.hpp"
#include "walk/lqsi/lqsi_controller.hpp"
#include "walk_test_helpers.hpp"

namespace walk::gait {
namespace {

using test::robot;

GaitTrajectory smallFlatGait(const GaitGenerator& g) { return g.generate(loadFootstepPlan(test::planPath("small_flat_10.yaml"))); }

TEST(ReplanHorizontalCog, ZeroShiftReproducesTheGeneratedCog) {
  const GaitGenerator gen(gaitLimitsFromModel(robot("small")));
  const GaitTrajectory gait = smallFlatGait(gen);
  GaitTrajectory g = gait;
  gen.replanHorizontalCog(g, std::vector<Eigen::Vector2d>(g.samples.size(), Eigen::Vector2d::Zero()));
  for (std::size_t k = 0; k < g.samples.size(); ++k) {
    EXPECT_LT((g.samples[k].p_WCog - gait.samples[k].p_WCog).norm(), 1e-12) << k;
    EXPECT_LT((g.samples[k].v_WCog - gait.samples[k].v_WCog).norm(), 1e-12) << k;
    EXPECT_LT((g.samples[k].a_WCog - gait.samples[k].a_WCog).norm(), 1e-9) << k;
  }
}

// The COG it gives is the LQSI's for the shifted reference (same c_z, ground height, initial
// state), and everything but the horizontal COG and model ZMP is kept.
TEST(ReplanHorizontalCog, GivesTheLqsiOfTheShiftedReference) {
  const GaitGenerator gen(gaitLimitsFromModel(robot("small")));
  const GaitTrajectory gait = smallFlatGait(gen);
  const std::size_t n = gait.samples.size();
  std::vector<Eigen::Vector2d> shift(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double t = gait.samples[k].t_s;
    shift[k] = Eigen::Vector2d(0.01 * std::sin(3.0 * t), -0.005 * std::sin(5.0 * t)) * (t > 0.5 ? 1.0 : 0.0);
  }
  GaitTrajectory g = gait;
  gen.replanHorizontalCog(g, shift);

  const LqsiReferenceSamples& ref = gait.lqsi_reference;
  ASSERT_GT(ref.size(), n);
  std::vector<double> rx(ref.size()), ry(ref.size());
  for (std::size_t k = 0; k < ref.size(); ++k) {
    rx[k] = ref.zmp_x_m[k] + shift[std::min(k, n - 1)].x();
    ry[k] = ref.zmp_y_m[k] + shift[std::min(k, n - 1)].y();
  }
  lqsi::LqsiController lq(gen.options().lqsi, static_cast<int>(ref.size()) - 1);
  lq.plan(ref.x0, ref.y0, lqsi::ReferenceWindow{rx, ry, ref.cog_z_m, ref.ground_z_m});
  double max_track = 0.0, max_moved = 0.0;
  for (std::size_t k = 0; k < n; ++k) {
    const GaitSample &a = g.samples[k], &b = gait.samples[k];
    EXPECT_NEAR(a.p_WCog.x(), lq.stateX(static_cast<int>(k))(0), 1e-12) << k;
    EXPECT_NEAR(a.p_WCog.y(), lq.stateY(static_cast<int>(k))(0), 1e-12) << k;
    EXPECT_NEAR(a.v_WCog.x(), lq.stateX(static_cast<int>(k))(1), 1e-12) << k;
    EXPECT_NEAR(a.p_WZmpModel.y(), lq.stateY(static_cast<int>(k))(2), 1e-12) << k;
    EXPECT_EQ(a.p_WCog.z(), b.p_WCog.z());
    EXPECT_EQ(a.p_WZmpRef, b.p_WZmpRef);
    EXPECT_EQ(a.X_WLeftSole.p, b.X_WLeftSole.p);
    EXPECT_EQ(a.X_WRightSole.p, b.X_WRightSole.p);
    EXPECT_EQ(a.phase, b.phase);
    max_track = std::max(max_track, (a.p_WZmpModel.head<2>() - (b.p_WZmpRef.head<2>() + shift[k])).norm());
    max_moved = std::max(max_moved, (a.p_WCog - b.p_WCog).norm());
  }
  // The model ZMP follows the shifted reference (the LQSI tracks it with Q = 1e6), so the COG moved.
  EXPECT_LT(max_track, 2e-3);
  EXPECT_GT(max_moved, 2e-3);
}

TEST(ReplanHorizontalCog, BadShiftsAreRejected) {
  const GaitGenerator gen(gaitLimitsFromModel(robot("small")));
  GaitTrajectory g = smallFlatGait(gen);
  std::vector<Eigen::Vector2d> shift(g.samples.size() - 1, Eigen::Vector2d::Zero());
  EXPECT_THROW(gen.replanHorizontalCog(g, shift), std::invalid_argument);
  shift.resize(g.samples.size(), Eigen::Vector2d::Zero());
  shift[10].x() = std::nan("");
  try {
    gen.replanHorizontalCog(g, shift);
    FAIL() << "a NaN shift was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sample 10"), std::string::npos) << e.what();
  }
}

TEST(NearestPointInsetInPolygon, ProjectsOntoTheShrunkPolygon) {
  const std::vector<Eigen::Vector2d> square{{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}};  // CCW
  const Eigen::Vector2d inside(0.5, 0.5);
  EXPECT_EQ(nearestPointInsetInPolygon(square, inside, 0.1), inside);
  EXPECT_LT((nearestPointInsetInPolygon(square, {0.5, -0.3}, 0.1) - Eigen::Vector2d(0.5, 0.1)).norm(), 1e-9);
  EXPECT_LT((nearestPointInsetInPolygon(square, {0.95, 0.5}, 0.1) - Eigen::Vector2d(0.9, 0.5)).norm(), 1e-9);
  // Beyond a corner: the shrunk polygon's corner.
  EXPECT_LT((nearestPointInsetInPolygon(square, {1.5, 1.7}, 0.1) - Eigen::Vector2d(0.9, 0.9)).norm(), 1e-9);
  EXPECT_THROW(nearestPointInsetInPolygon({{0.0, 0.0}, {1.0, 0.0}}, inside, 0.0), std::invalid_argument);
}

// The small robot's flat walk without the hand tasks: its true ZMP leaves the support (the arms
// swing freely for the L_z task). The filter lowers the ZMP error and brings it inside.
TEST(ZmpDynamicsFilter, LowersTheTrueZmpErrorAndBringsItInside) {
  const Model& model = robot("small");
  const GaitLimits limits = gaitLimitsFromModel(model);
  const GaitGenerator gen(limits);
  const WalkPlanner planner(model, WalkPlannerOptions{});  // no hand tasks
  const ZmpDynamicsFilterResult r = ZmpDynamicsFilter(model, limits, gen, planner).run(smallFlatGait(gen));
  ASSERT_GE(r.passes.size(), 2u);
  for (const ZmpFilterPass& p : r.passes) {
    ASSERT_TRUE(p.ik_success) << p.ik_message;
    std::printf("small flat, no hand tasks, pass %d: min margin %.2f mm, %d samples outside, max |e| %.2f mm, RMS %.2f mm\n",
                p.pass, p.min_margin_m * 1e3, p.samples_outside, p.max_error_m * 1e3, p.rms_error_m * 1e3);
  }
  EXPECT_LT(r.passes[0].min_margin_m, 0.0);
  EXPECT_LT(r.passes[1].max_error_m, r.passes[0].max_error_m);
  EXPECT_LT(r.passes[1].rms_error_m, 0.5 * r.passes[0].rms_error_m);
  EXPECT_GT(r.best().min_margin_m, 0.0);
  EXPECT_GT(r.best_pass, 0);
  // What it returns is consistent: the best pass's dynamics are those of its plan.
  const WalkDynamics d = walkDynamics(model, limits, r.gait, r.plan);
  double m = 1e9;
  for (double v : d.support_margin_m) m = std::min(m, v);
  EXPECT_DOUBLE_EQ(m, r.best().min_margin_m);
  EXPECT_EQ(r.dynamics.p_WZmp.size(), r.plan.size());
}

// With the true ZMP already inside by stop_margin_m the filter only evaluates (pass 0).
TEST(ZmpDynamicsFilter, StopsAtPassZeroWhenTheMarginIsAlreadyPositive) {
  const Model& model = robot("small");
  const GaitLimits limits = gaitLimitsFromModel(model);
  const GaitGenerator gen(limits);
  const WalkPlanner planner(model, test::walkOptionsFor("small"));  // hand tasks: 7.3 mm inside
  const GaitTrajectory gait = smallFlatGait(gen);
  const ZmpDynamicsFilterResult r = ZmpDynamicsFilter(model, limits, gen, planner).run(gait);
  ASSERT_EQ(r.passes.size(), 1u);
  EXPECT_EQ(r.best_pass, 0);
  EXPECT_GT(r.best().min_margin_m, 0.002);
  for (std::size_t k = 0; k < gait.samples.size(); ++k) EXPECT_EQ(r.gait.samples[k].p_WCog, gait.samples[k].p_WCog);
}

TEST(ZmpDynamicsFilter, BadOptionsAreRejectedWithTheirName) {
  const Model& model = robot("small");
  const GaitLimits limits = gaitLimitsFromModel(model);
  const GaitGenerator gen(limits);
  const WalkPlanner planner(model);
  auto message = [&](ZmpDynamicsFilterOptions o) -> std::string {
    try {
      ZmpDynamicsFilter f(model, limits, gen, planner, o);
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "";
  };
  ZmpDynamicsFilterOptions o;
  o.gain = 0.0;
  EXPECT_NE(message(o).find("gain"), std::string::npos);
  o = {};
  o.max_passes = -1;
  EXPECT_NE(message(o).find("max_passes"), std::string::npos);
  o = {};
  o.max_shift_m = 0.0;
  EXPECT_NE(message(o).find("max_shift_m"), std::string::npos);
  o = {};
  o.target_inset_m = -0.001;
  EXPECT_NE(message(o).find("target_inset_m"), std::string::npos);
}

}  // namespace
}  // namespace walk::gait
