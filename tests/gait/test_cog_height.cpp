// COG height modes: constant, terrain-following (higher on a block, lower under an overhead
// obstacle), profile; c_z - p_z kept in range and c_z smooth.
#include <gtest/gtest.h>

#include <cmath>

#include "gait_test_helpers.hpp"
#include "walk/gait/cog_height.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/gait/zmp_reference_builder.hpp"

using namespace walk;
using namespace walk::gait;
using namespace walk::gait::test;

namespace {

using Built = BuiltReference;
Built build(FootstepPlan plan, const GaitLimits& L) { return buildReference(std::move(plan), L); }

// max |c_z''| from second differences, and the largest change of c_z'' between samples.
struct Smoothness {
  double max_acc = 0.0, max_acc_jump = 0.0;
};
Smoothness smoothnessAt(const CogHeightTrajectory& cz, double duration, double dt) {
  Smoothness s;
  double prev = NAN;
  for (double t = dt; t < duration - dt; t += dt) {
    const double a = (cz.position(t + dt) - 2 * cz.position(t) + cz.position(t - dt)) / (dt * dt);
    s.max_acc = std::max(s.max_acc, std::abs(a));
    if (!std::isnan(prev)) s.max_acc_jump = std::max(s.max_acc_jump, std::abs(a - prev));
    prev = a;
  }
  return s;
}

// c_z'' is continuous when the largest change between neighbouring samples halves with the
// sample time (a step in c_z'' would keep its size).
Smoothness smoothness(const CogHeightTrajectory& cz, double duration) {
  Smoothness s = smoothnessAt(cz, duration, 0.005);
  const Smoothness fine = smoothnessAt(cz, duration, 0.0025);
  EXPECT_LT(fine.max_acc_jump, 0.6 * s.max_acc_jump + 1e-12) << "c_z'' has a step";
  return s;
}

double minHeightAboveZmp(const Built& b, const CogHeightTrajectory& cz) {
  double m = INFINITY;
  for (double t = 0; t <= b.schedule.duration(); t += 0.005) m = std::min(m, cz.position(t) - b.zmp.position(t).z());
  return m;
}

}  // namespace

TEST(CogHeight, ConstantModeHoldsTheHeight) {
  const Built b = build(loadFootstepPlan(scenarioPath("small_flat_10.yaml")), smallLimits());
  const CogHeightTrajectory cz = buildCogHeight(b.plan, b.schedule, b.footholds, b.zmp, smallLimits());
  for (double t = 0; t <= b.schedule.duration(); t += 0.1) EXPECT_DOUBLE_EQ(cz.position(t), 0.19);
  EXPECT_GE(cz.duration(), b.schedule.duration() - 1e-9);
}

TEST(CogHeight, TerrainModeFollowsTheStairsSmoothly) {
  const GaitLimits& L = smallLimits();
  const Built b = build(loadFootstepPlan(scenarioPath("small_stairs.yaml")), L);
  const CogHeightTrajectory cz = buildCogHeight(b.plan, b.schedule, b.footholds, b.zmp, L);
  // Mid-SSP: nominal height above the stance sole.
  for (const SupportInterval& iv : b.schedule.intervals()) {
    if (iv.phase != SupportPhase::ssp) continue;
    // Mid-SSP: rises end and descents start no earlier than that.
    const double t = 0.5 * (iv.t0_s + iv.t1_s);
    const double ground = b.footholds[static_cast<std::size_t>(iv.step)][static_cast<std::size_t>(index(iv.stance))].p.z();
    EXPECT_NEAR(cz.position(t), ground + b.plan.cog_height.height_m, 1e-9) << "step " << iv.step;
  }
  const double top = b.plan.terrain.find("top")->top_z_m;
  double highest = 0.0;
  for (double t = 0; t <= b.schedule.duration(); t += 0.01) highest = std::max(highest, cz.position(t));
  EXPECT_NEAR(highest, top + b.plan.cog_height.height_m, 1e-9);  // higher on the platform
  EXPECT_GT(minHeightAboveZmp(b, cz), L.min_cog_height_m + 0.02);  // margin kept during the changes
  const Smoothness s = smoothness(cz, b.schedule.duration());
  EXPECT_LT(s.max_acc, 3.0);  // m/s^2: below 0.3 g
  EXPECT_GT(s.max_acc, 0.1);  // it does change
}

TEST(CogHeight, TerrainModeLowersUnderAnOverheadObstacleAndRisesOnABlock) {
  const GaitLimits& L = adultLimits();
  const Built b = build(loadFootstepPlan(scenarioPath("adult_overhead_block.yaml")), L);
  const std::vector<double> targets = terrainCogTargets(b.plan, b.schedule, b.footholds, b.zmp, L);
  const CogHeightTrajectory cz = buildCogHeight(b.plan, b.schedule, b.footholds, b.zmp, L);
  const terrain::TerrainObject& beam = *b.plan.terrain.find("beam");
  // At every sample where the ZMP is under the beam, the top of the robot stays below it.
  int under = 0;
  double lowest = INFINITY, highest = 0.0;
  for (double t = 0; t <= b.schedule.duration(); t += 0.01) {
    const Eigen::Vector3d p = b.zmp.position(t);
    if (beam.contains(p.x(), p.y())) {
      ++under;
      EXPECT_LT(cz.position(t) + L.top_above_cog_m, beam.bottom_z_m) << "t = " << t;
    }
    lowest = std::min(lowest, cz.position(t));
    highest = std::max(highest, cz.position(t));
  }
  EXPECT_GT(under, 10);
  EXPECT_NEAR(lowest, beam.bottom_z_m - L.top_above_cog_m - 0.01, 1e-9);  // lowered
  EXPECT_NEAR(highest, 0.10 + 0.70, 1e-9);                                 // raised on the block
  EXPECT_NEAR(cz.position(b.schedule.duration()), 0.80, 1e-9);
  EXPECT_NEAR(targets.front(), 0.70, 1e-9);  // recovers the nominal height around the beam
  EXPECT_GT(minHeightAboveZmp(b, cz), L.min_cog_height_m);
  EXPECT_LT(smoothness(cz, b.schedule.duration()).max_acc, 3.0);
}

TEST(CogHeight, ProfileModeInterpolatesTheKnotsSmoothly) {
  const GaitLimits& L = smallLimits();
  const Built b = build(parseFootstepPlan(smallPlanHeader("{mode: profile, points: [[0.5, 0.19], [1.5, 0.17], [2.5, 0.195]]}") +
                                          straightSteps(4, 0.05)),
                        L);
  const CogHeightTrajectory cz = buildCogHeight(b.plan, b.schedule, b.footholds, b.zmp, L);
  EXPECT_DOUBLE_EQ(cz.position(0.0), 0.19);
  EXPECT_DOUBLE_EQ(cz.position(1.5), 0.17);
  EXPECT_DOUBLE_EQ(cz.position(2.5), 0.195);
  EXPECT_DOUBLE_EQ(cz.position(b.schedule.duration()), 0.195);
  EXPECT_NEAR(cz.position(1.0), 0.18, 1e-12);  // symmetric 9th-degree blend: half-way at mid-time
  EXPECT_NEAR(cz.velocity(1.5), 0.0, 1e-12);
  EXPECT_GT(smoothness(cz, b.schedule.duration()).max_acc, 0.0);
}

TEST(CogHeight, OutOfRangeHeightsAreRejectedWithTheStep) {
  const GaitLimits& L = smallLimits();
  // Profile dipping below the robot's minimum, first during the initial stance.
  {
    const Built b = build(parseFootstepPlan(smallPlanHeader("{mode: profile, points: [[0, 0.19], [1.6, 0.10], [3.0, 0.19]]}") +
                                            straightSteps(4, 0.05)),
                          L);
    expectPlanError([&] { buildCogHeight(b.plan, b.schedule, b.footholds, b.zmp, L); }, -1,
                    "initial stance: COG height c_z - p_z = 0.126 m at t = 0.940 s (double support, the ZMP at z 0.000 m) "
                    "is outside the robot's range");
  }
  // Constant height walking down a block: c_z - p_z grows past the straight-leg height.
  {
    FootstepPlan p = parseFootstepPlan(
        "robot: small\ndefaults: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.02}\n"
        "cog_height: {mode: constant, height_m: 0.20}\n"
        "initial:\n  left: {x: 0, y: 0.04, z: 0.05, yaw: 0}\n  right: {x: 0, y: -0.04, z: 0.05, yaw: 0}\n"
        "steps:\n  - {side: right, x: 0.12, y: -0.04, z: 0, yaw: 0}\n  - {side: left, x: 0.12, y: 0.04, z: 0, yaw: 0}\n"
        "terrain:\n  - {id: blk, type: box, center: [0, 0, 0.025], size: [0.12, 0.3, 0.05]}\n");
    const Built b = build(std::move(p), L);
    expectPlanError([&] { buildCogHeight(b.plan, b.schedule, b.footholds, b.zmp, L); }, 0,
                    "is outside the robot's range [0.128, 0.213] m (cog_height mode 'constant')");
  }
  // Constant height under an overhead obstacle: the head would hit it.
  {
    FootstepPlan p = loadFootstepPlan(scenarioPath("adult_overhead_block.yaml"));
    p.cog_height.mode = CogHeightMode::constant;
    p.terrain.remove("block");
    for (auto& s : p.steps) {
      s.placement.z_m = 0.0;
      s.cog_height_m.reset();
    }
    const Built b = build(std::move(p), adultLimits());
    expectPlanError([&] { buildCogHeight(b.plan, b.schedule, b.footholds, b.zmp, adultLimits()); }, 2,
                    "m) would hit an overhead obstacle at 1.300 m (cog_height mode 'constant'");
  }
  // Overhead obstacle too low to pass.
  {
    FootstepPlan p = parseFootstepPlan(smallPlanHeader("{mode: terrain, height_m: 0.19}") + straightSteps(6, 0.05) +
                                       "terrain:\n  - {id: low, type: overhead, center: [0.2, 0, 0.35], size: [0.1, 1, 0.1]}\n");
    const Built b = build(std::move(p), L);
    expectPlanError([&] { buildCogHeight(b.plan, b.schedule, b.footholds, b.zmp, L); }, 1,
                    "step 1: an overhead obstacle at 0.300 m leaves the COG 0.073 m above the ground, below the robot's minimum of 0.128 m");
  }
}
