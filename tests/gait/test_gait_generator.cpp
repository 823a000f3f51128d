// The whole gait: samples, feet, COG from the LQSI following the ZMP reference, ends at rest.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gait_test_helpers.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/lqsi/true_zmp.hpp"

using namespace walk;
using namespace walk::gait;
using namespace walk::gait::test;

namespace {

const GaitLimits& limitsFor(const FootstepPlan& p) { return p.robot == "small" ? smallLimits() : adultLimits(); }

GaitTrajectory generateFile(const std::string& file) {
  const FootstepPlan plan = loadFootstepPlan(scenarioPath(file));
  return GaitGenerator(limitsFor(plan)).generate(plan);
}

struct ZmpErrors {
  double model_max = 0.0, true_max = 0.0, true_mean = 0.0;
};
ZmpErrors zmpErrors(const GaitTrajectory& g) {
  std::vector<double> cx, cy, cz, pz;
  for (const GaitSample& s : g.samples) {
    cx.push_back(s.p_WCog.x());
    cy.push_back(s.p_WCog.y());
    cz.push_back(s.p_WCog.z());
    pz.push_back(s.p_WZmpRef.z());
  }
  const auto tx = lqsi::trueZmp(cx, cz, pz, g.dt_s), ty = lqsi::trueZmp(cy, cz, pz, g.dt_s);
  ZmpErrors e;
  for (std::size_t k = 0; k < g.samples.size(); ++k) {
    const GaitSample& s = g.samples[k];
    e.model_max = std::max(e.model_max, (s.p_WZmpModel - s.p_WZmpRef).head<2>().norm());
    const double te = std::hypot(tx[k] - s.p_WZmpRef.x(), ty[k] - s.p_WZmpRef.y());
    e.true_max = std::max(e.true_max, te);
    e.true_mean += te / static_cast<double>(g.samples.size());
  }
  return e;
}

}  // namespace

TEST(GaitGenerator, SamplesCoverTheScheduleAtTheLqsiSampleTime) {
  const GaitTrajectory g = generateFile("small_flat_10.yaml");
  EXPECT_DOUBLE_EQ(g.dt_s, 0.005);
  EXPECT_NEAR(g.duration(), g.schedule.duration(), 0.5 * g.dt_s);
  for (std::size_t k = 0; k < g.samples.size(); ++k) EXPECT_NEAR(g.samples[k].t_s, 0.005 * k, 1e-12);
  EXPECT_EQ(g.footholds.size(), 11u);
}

TEST(GaitGenerator, ModelAndTrueZmpFollowTheReference) {
  for (const char* file : {"small_flat_10.yaml", "small_stairs.yaml", "adult_flat_10.yaml", "adult_overhead_block.yaml"}) {
    SCOPED_TRACE(file);
    const ZmpErrors e = zmpErrors(generateFile(file));
    RecordProperty(std::string(file) + "_model_max_mm", std::to_string(1e3 * e.model_max));
    RecordProperty(std::string(file) + "_true_max_mm", std::to_string(1e3 * e.true_max));
    EXPECT_LT(e.model_max, 0.001);  // the LQSI's point-mass ZMP within 1 mm of the reference
    EXPECT_LT(e.true_max, 0.002);   // the varying-height pendulum's ZMP of the COG path within 2 mm
    EXPECT_LT(e.true_mean, 0.0005);
  }
}

TEST(GaitGenerator, EndsAtRestBetweenTheFeet) {
  const GaitTrajectory g = generateFile("small_flat_10.yaml");
  const GaitSample& last = g.samples.back();
  EXPECT_LT(last.v_WCog.norm(), 1e-3);
  EXPECT_LT((last.p_WCog.head<2>() - last.p_WZmpRef.head<2>()).norm(), 1e-3);
  EXPECT_NEAR(last.p_WZmpRef.x(), 0.46, 1e-9);
  EXPECT_EQ(last.phase, SupportPhase::dsp);
  // And starts at rest on the initial reference.
  EXPECT_LT(g.samples.front().v_WCog.norm(), 1e-12);
}

TEST(GaitGenerator, FeetFollowFootholdsAndSwingTrajectories) {
  const GaitTrajectory g = generateFile("small_stairs.yaml");
  const int n_steps = static_cast<int>(g.footholds.size()) - 1;
  for (std::size_t k = 1; k < g.samples.size(); ++k) {
    const GaitSample& s = g.samples[k];
    const GaitSample& prev = g.samples[k - 1];
    if (s.phase == SupportPhase::dsp) {
      const auto& f = g.footholds[static_cast<std::size_t>(std::clamp(s.step + 1, 0, n_steps))];
      EXPECT_LT((s.X_WLeftSole.p - f[0].p).norm(), 1e-12);
      EXPECT_LT((s.X_WRightSole.p - f[1].p).norm(), 1e-12);
      EXPECT_LT(s.v_WLeftSole.norm() + s.v_WRightSole.norm(), 1e-12);
    } else {
      // The stance foot does not move; the swing foot's velocity matches its motion.
      EXPECT_LT((s.sole(s.stance).p - prev.sole(s.stance).p).norm(), 1e-12);
      const Side sw = otherSide(s.stance);
      if (prev.phase == SupportPhase::ssp) {
        const Eigen::Vector3d v_fd = (s.sole(sw).p - prev.sole(sw).p) / g.dt_s;
        const Eigen::Vector3d v_mid = 0.5 * ((sw == Side::Left ? s.v_WLeftSole : s.v_WRightSole) +
                                             (sw == Side::Left ? prev.v_WLeftSole : prev.v_WRightSole));
        EXPECT_LT((v_fd - v_mid).norm(), 5e-3);  // m/s: O(dt^2) difference of the two estimates
      }
    }
    // Stance switches only at touch-down (SSP -> DSP), never at lift-off.
    if (prev.phase == SupportPhase::dsp && s.phase == SupportPhase::ssp) {
      EXPECT_EQ(prev.stance, s.stance);
    }
    if (prev.phase == SupportPhase::ssp && s.phase == SupportPhase::dsp && s.step + 1 < n_steps) {
      EXPECT_NE(prev.stance, s.stance);
    }
  }
}

TEST(GaitGenerator, CogStaysAboveTheZmpWithMarginOnEveryScenario) {
  for (const char* file : {"small_stairs.yaml", "small_slope_10deg.yaml", "small_turn_90.yaml", "adult_stairs.yaml",
                           "adult_overhead_block.yaml"}) {
    SCOPED_TRACE(file);
    const FootstepPlan plan = loadFootstepPlan(scenarioPath(file));
    const GaitTrajectory g = GaitGenerator(limitsFor(plan)).generate(plan);
    double margin = INFINITY;
    for (const GaitSample& s : g.samples) margin = std::min(margin, s.p_WCog.z() - s.p_WZmpRef.z());
    EXPECT_GE(margin, limitsFor(plan).min_cog_height_m);
    EXPECT_LT(zmpErrors(g).true_max, 0.01);
  }
}

TEST(GaitGenerator, PelvisYawFollowsTheTurn) {
  const GaitTrajectory g = generateFile("small_turn_90.yaml");
  EXPECT_NEAR(g.samples.front().yaw_WPelvis_rad, 0.0, 1e-12);
  EXPECT_NEAR(g.samples.back().yaw_WPelvis_rad, 1.5708, 1e-12);  // the plan's final yaw
  double max_rate = 0.0;
  for (std::size_t k = 1; k < g.samples.size(); ++k) {
    max_rate = std::max(max_rate, std::abs(g.samples[k].yaw_WPelvis_rad - g.samples[k - 1].yaw_WPelvis_rad) / g.dt_s);
  }
  EXPECT_LT(max_rate, 2.0);  // rad/s: smooth, no wrap-around jumps
}

TEST(GaitGenerator, RejectsABadPlanBeforeSolving) {
  const FootstepPlan plan = parseFootstepPlan(smallPlanHeader() + straightSteps(3, 0.05) +
                                              "  - {side: left, x: 0.60, y: 0.04, z: 0, yaw: 0}\n");
  const GaitGenerator gen(smallLimits());
  expectPlanError([&] { gen.generate(plan); }, 3, "step 3: 0.46 m from the stance foot, beyond the leg's reach");
}

// Heel lift (HeelLiftOptions): off by default; on, a trailing foot a foot length behind the
// stance foot lifts its heel about its toe line in the DSP before its swing (the toe line stays
// on its foothold), continuously into the swing; the feet close together on flat ground never do.
TEST(GaitGenerator, HeelLiftRaisesOnlyTheFarTrailingFootAboutItsToeLine) {
  const GaitLimits& L = smallLimits();
  const FootstepPlan stairs = loadFootstepPlan(scenarioPath("small_stairs.yaml"));
  const FootstepPlan flat = loadFootstepPlan(scenarioPath("small_flat_10.yaml"));
  GaitOptions on;
  on.heel_lift.enabled = true;
  auto maxLift = [](const GaitTrajectory& g) {
    double m = 0.0;
    for (const GaitSample& s : g.samples) m = std::max({m, s.heel_lift_rad[0], s.heel_lift_rad[1]});
    return m;
  };
  EXPECT_EQ(maxLift(GaitGenerator(L).generate(stairs)), 0.0);
  EXPECT_EQ(maxLift(GaitGenerator(L, on).generate(flat)), 0.0);
  const GaitTrajectory g = GaitGenerator(L, on).generate(stairs);
  EXPECT_NEAR(maxLift(g), on.heel_lift.peak_pitch_rad, 1e-6);
  int dsp_lifted = 0;
  const Eigen::Vector3d toe_S(L.foot_max_S.x(), 0.0, 0.0);
  for (std::size_t k = 0; k < g.samples.size(); ++k) {
    const GaitSample& s = g.samples[k];
    for (Side side : {Side::Left, Side::Right}) {
      if (k > 0) {
        EXPECT_LT((s.sole(side).p - g.samples[k - 1].sole(side).p).norm(), 0.01) << k;
      }
      if (s.phase != SupportPhase::dsp || s.heel_lift_rad[static_cast<std::size_t>(index(side))] == 0.0) continue;
      ++dsp_lifted;
      EXPECT_NE(side, s.stance) << k;
      // The toe line is where the flat foothold's is (its position before the lift).
      const SupportState st = g.schedule.at(s.t_s);
      const Pose& X_flat = g.footholds[static_cast<std::size_t>(st.step + 1)][static_cast<std::size_t>(index(side))];
      EXPECT_LT((s.sole(side) * toe_S - X_flat * toe_S).norm(), 1e-12) << k;
    }
  }
  EXPECT_GT(dsp_lifted, 0);
}
