// Small robot, 3 stairs of 3 cm up and down (scenarios/plans/small_stairs.yaml): the planar leg
// geometry that chooses the gait (docs/FOOTSTEP_PLAN.md, "Small stairs: geometry"), the walk solved
// at every sample with the chosen options, and a scratch driver for plan / option variants.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "walk/gait/heel_lift.hpp"
#include "walk/gait/leg_reach.hpp"
#include "walk/ik/whole_body_ik.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "planar_leg.hpp"
#include "stairs_walk_dump.hpp"
#include "walk_test_helpers.hpp"

namespace walk::gait {
namespace {

using test::robot;
using test::flatSole;
using test::PlanarLeg;
using test::qIndex;

// The planar leg of this robot (planar_leg.hpp).
PlanarLeg planarLeg(const Eigen::Vector3d& p_WHip, const Pose& X_WSole) { return test::planarLeg(test::kSmallLeg, p_WHip, X_WSole); }

void gaitGeometry(const GaitTrajectory& g, const GaitLimits& lim, double hip_dx, const char* path) {
  FILE* f = std::fopen(path, "w");
  if (!f) return;
  std::fprintf(f, "t,phase,stance,step,cz,lkn,lap,lhp,lr,rkn,rap,rhp,rr\n");
  for (const GaitSample& s : g.samples) {
    std::fprintf(f, "%.3f,%d,%d,%d,%.4f", s.t_s, s.phase == SupportPhase::ssp ? 1 : 0, s.stance == Side::Left ? 0 : 1,
                 s.step, s.p_WCog.z());
    for (Side side : {Side::Left, Side::Right}) {
      Eigen::Vector3d hip = hipPosition(lim, side, s.p_WCog, s.yaw_WPelvis_rad);
      hip.x() += hip_dx * std::cos(s.yaw_WPelvis_rad);
      hip.y() += hip_dx * std::sin(s.yaw_WPelvis_rad);
      hip.z() += std::getenv("SMALL_STAIRS_HIPDZ") ? std::atof(std::getenv("SMALL_STAIRS_HIPDZ")) : 0.0;
      const PlanarLeg p = planarLeg(hip, s.sole(side));
      std::fprintf(f, ",%.3f,%.3f,%.3f,%.4f", p.reachable ? p.knee_rad : -9.0, p.ankle_pitch_rad, p.hip_pitch_rad,
                   p.hip_to_sole_m);
    }
    std::fprintf(f, "\n");
  }
  std::fclose(f);
}

// Scratch driver (prints, asserts nothing): the gait -> IK -> walkDynamics pipeline on a plan copy
// with options from the environment; `--gtest_also_run_disabled_tests --gtest_filter='*Scratch*'`.
//   SMALL_STAIRS_PLAN=path  SMALL_STAIRS_CSV=ik.csv  SMALL_STAIRS_GEO=gait.csv [SMALL_STAIRS_GEO_ONLY=1]
//   SMALL_STAIRS_HIPDX / _HIPDZ (hip offset from the zero-posture COG-hip offset, gait.csv only)
//   SS_HL=min_behind,lift_off,peak,dsp_fraction,peak_fraction,end_fraction  SS_RISE=rise_fraction
//   SS_COG=step_down_over_higher_foot,reach_cap_fraction,landing_descent_in_ssp
//   SS_POSTURE=gain,waist_pitch_weight,other_weight  SS_NOLZ=1 (angular-momentum task off)
TEST(SmallStairs, DISABLED_ScratchDriver) {
  const Model& model = robot("small");
  const char* plan_env = std::getenv("SMALL_STAIRS_PLAN");
  const FootstepPlan fp = loadFootstepPlan(plan_env ? plan_env : test::planPath("small_stairs.yaml"));
  GaitOptions go = test::terrainGaitOptions("small");
  if (std::getenv("SS_STAIR_OPTIONS")) go = test::stairsGaitOptions("small");
  if (const char* hl = std::getenv("SS_HL")) {  // min_behind,lift_off,peak,dsp_fraction,peak_fraction,end_fraction
    std::sscanf(hl, "%lf,%lf,%lf,%lf,%lf,%lf", &go.heel_lift.min_behind_fraction, &go.heel_lift.lift_off_pitch_rad,
                &go.heel_lift.peak_pitch_rad, &go.heel_lift.dsp_fraction, &go.heel_lift.peak_fraction,
                &go.heel_lift.end_fraction);
  }
  if (const char* c = std::getenv("SS_COG")) {  // step_down_over_higher_foot,reach_cap_fraction
    int hi = 0, ld = 0;
    std::sscanf(c, "%d,%lf,%d", &hi, &go.cog_height.reach_cap_fraction, &ld);
    go.cog_height.landing_descent_in_ssp = ld != 0;
    go.cog_height.step_down_over_higher_foot = hi != 0;
  }
  if (const char* rf = std::getenv("SS_RISE")) go.swing.rise_fraction = std::atof(rf);
  if (const char* geo = std::getenv("SMALL_STAIRS_GEO")) {
    const GaitLimits lim = gaitLimitsFromModel(model);
    const double dx = std::getenv("SMALL_STAIRS_HIPDX") ? std::atof(std::getenv("SMALL_STAIRS_HIPDX")) : 0.0;
    std::printf("p_CogLeftHip %.4f %.4f %.4f\n", lim.p_CogLeftHip.x(), lim.p_CogLeftHip.y(), lim.p_CogLeftHip.z());
    gaitGeometry(GaitGenerator(lim, go).generate(fp), lim, dx, geo);
    if (std::getenv("SMALL_STAIRS_GEO_ONLY")) return;
  }
  WalkPlannerOptions po = test::walkOptionsFor("small");
  if (const char* pg = std::getenv("SS_POSTURE")) {  // gain,waist_pitch_weight,other_weight
    double gain = 0, ww = 1, other = 0;
    std::sscanf(pg, "%lf,%lf,%lf", &gain, &ww, &other);
    po.ik.posture_gain = gain;
    po.ik.posture_weights = Eigen::VectorXd::Constant(model.nq(), other);
    po.ik.posture_weights(qIndex(model, "waist_pitch")) = ww;
  }
  if (std::getenv("SS_NOLZ")) po.angular_momentum_task = false;
  const test::Walk w = test::runWalk(model, fp, po, go);
  std::printf("samples %zu of %zu: %s\n", w.plan.size(), w.gait.samples.size(), w.plan.message.c_str());
  if (w.plan.success) {
    double max_p = 0, max_o = 0, min_zmp = 1e9, t_zmp = 0;
    int outside = 0;
    for (std::size_t k = 0; k < w.plan.size(); ++k) {
      max_p = std::max(max_p, w.plan.max_position_error_m[k]);
      max_o = std::max(max_o, w.plan.max_orientation_error_rad[k]);
    }
    const double lim_margin = test::limitStats(model, w.plan, 0.0).margin_rad;
    const WalkDynamics d = walkDynamics(model, w.limits, w.gait, w.plan);
    for (std::size_t k = 0; k < d.support_margin_m.size(); ++k) {
      if (d.support_margin_m[k] < 0) ++outside;
      if (d.support_margin_m[k] < min_zmp) min_zmp = d.support_margin_m[k], t_zmp = w.gait.samples[k].t_s;
    }
    std::printf("max residual %.3f mm / %.3f mrad, min joint-limit margin %.4f rad, min true-ZMP margin %.2f mm at t = %.3f s, %d samples outside\n",
                max_p * 1e3, max_o * 1e3, lim_margin, min_zmp * 1e3, t_zmp, outside);
  }
  if (const char* csv = std::getenv("SMALL_STAIRS_CSV")) test::dumpStairsWalk(model, test::kSmallLeg, w, csv);
}

// --- Feasibility of the stairs from the planar leg (URDF: thigh = shank = 0.09 m, ankle 0.025 m
// above the sole, foot x -0.04..+0.06 m, knee [0, 2.3], ankle pitch [-1, 1], hip pitch [-1.6, 0.6]).

TEST(SmallStairsGeometry, PlanarLegMatchesTheUrdf) {
  const GaitLimits L = gaitLimitsFromModel(robot("small"));
  EXPECT_NEAR(L.leg_length_m, 0.205, 1e-9);  // 0.09 + 0.09 + 0.025 (hip-pitch axis to sole)
  EXPECT_NEAR(L.foot_min_S.x(), -0.04, 1e-3);
  EXPECT_NEAR(L.foot_max_S.x(), 0.06, 1e-3);
  // Straight leg: knee 0; 0.15 m hip over the sole: knee 2 acos(0.125 / 0.18), shank as far forward
  // as the knee half-bend (0.80 rad, 46 deg), ankle pitch minus that.
  const PlanarLeg straight = planarLeg(Eigen::Vector3d(0, 0, 0.205 - 1e-7), flatSole(0, 0));
  EXPECT_NEAR(straight.knee_rad, 0.0, 0.01);
  const PlanarLeg crouch = planarLeg(Eigen::Vector3d(0, 0, 0.15), flatSole(0, 0));
  EXPECT_NEAR(crouch.knee_rad, 2 * std::acos(0.125 / 0.18), 1e-9);
  EXPECT_NEAR(crouch.ankle_pitch_rad, -std::acos(0.125 / 0.18), 1e-9);
}

// The lead's estimate: with the hip 0.15 m above the stance (lower) sole, a FLAT trailing foot
// 3 cm higher cannot be held for any forward offset of the hip: the hip is only 0.095 m above
// its ankle, the shank tilt (leg-line angle + knee half-bend) is >= 1.0 rad.
TEST(SmallStairsGeometry, FlatTrailingFootAtAStepDownNeedsMoreThanTheAnkleRange) {
  for (double spacing : {0.104, 0.11}) {
    for (double e = -0.05; e <= 0.15; e += 0.005) {  // hip ahead of the stance sole
      const PlanarLeg t = planarLeg(Eigen::Vector3d(e, 0, 0.15), flatSole(-spacing, 0.03));
      EXPECT_LT(t.ankle_pitch_rad, -0.99) << "hip " << e << " m ahead, spacing " << spacing;
    }
  }
}

// Both feet flat at a step down (upper sole at 0, lower sole `spacing` ahead and 3 cm down): over
// the hip positions a DSP passes (x 0.02..0.10 m ahead of the upper sole, z 0.10..0.18 m above it,
// 5 mm x 2.5 mm grid) the largest limit margin of the worse leg (every joint inside its limits,
// hip-to-sole <= 0.97 x leg length), and how many x columns have a feasible cell.
test::DspRoom dspRoom(double spacing, double heel_pitch_rad) {
  const GaitLimits L = gaitLimitsFromModel(robot("small"));
  const Pose upper = heelLiftPose(flatSole(0, 0), heel_pitch_rad, L.foot_max_S.x());
  const test::HipGrid grid{0.02, 0.005, 17, 0.10, 0.0025, 33};
  return test::dspRoom(test::kSmallLeg, grid, upper, flatSole(spacing, -0.03), 0.97 * L.leg_length_m);
}

TEST(SmallStairsGeometry, AStepDownDspNeedsTheTrailingHeelLifted) {
  for (double spacing : {0.106, 0.11}) {
    const test::DspRoom flat = dspRoom(spacing, 0.0), lifted = dspRoom(spacing, 0.5);
    std::printf("step-down DSP, soles %.3f m apart: flat feet %d of 17 hip columns feasible, best margin %.3f rad; "
                "upper heel lifted 0.5 rad: %d columns, best margin %.3f rad\n",
                spacing, flat.columns, flat.best_margin_rad, lifted.columns, lifted.best_margin_rad);
    // Flat: room at only some hip positions (7 of 17 columns at 0.11 m, 14 at 0.106 m) and at most
    // 0.131 rad from a limit; the upper heel lifted: every column, about three times the margin.
    EXPECT_LT(flat.columns, 17);
    EXPECT_EQ(lifted.columns, 17);
    EXPECT_GT(lifted.best_margin_rad, 2.5 * flat.best_margin_rad);
  }
}

// The chosen gait at every planned sample (before the IK): every supporting leg of the gait
// target within 0.97 x leg length (the generator's own check), and the swing foot's rectangle
// (corners, edge midpoints) above the stairs at every sample: the swing clears the stair edges.
TEST(SmallStairs, GaitClearsTheStairEdges) {
  const Model& model = robot("small");
  const FootstepPlan fp = loadFootstepPlan(test::planPath("small_stairs.yaml"));
  const GaitLimits L = gaitLimitsFromModel(model);
  const GaitTrajectory g = GaitGenerator(L, test::stairsGaitOptions("small")).generate(fp);
  double min_clearance = 1e9;
  for (const GaitSample& s : g.samples) {
    if (s.phase != SupportPhase::ssp) continue;
    const Side sw = otherSide(s.stance);
    const Eigen::Vector2d lo = L.footMin(sw), hi = L.footMax(sw);
    for (double fx : {0.0, 0.5, 1.0})
      for (double fy : {0.0, 0.5, 1.0}) {
        const Eigen::Vector3d c = s.sole(sw) * Eigen::Vector3d(lo.x() + fx * (hi.x() - lo.x()), lo.y() + fy * (hi.y() - lo.y()), 0.0);
        min_clearance = std::min(min_clearance, c.z() - fp.terrain.groundHeight(c.x(), c.y()));
      }
  }
  // Lift-off and touch-down samples sit on the tread (0); nothing below it.
  EXPECT_GE(min_clearance, -1e-6);
}

// Issue 4 on the small stairs: every sample solved within the IK tolerances and the joint limits.
// The true ZMP (walkDynamics) is printed, not asserted (docs/FOOTSTEP_PLAN.md: it leaves the
// support polygon at some DSP samples).
TEST(SmallStairs, EverySampleSolvedInsideTheLimits) {
  const Model& model = robot("small");
  const FootstepPlan fp = loadFootstepPlan(test::planPath("small_stairs.yaml"));
  const test::Walk w = test::runWalk(model, fp, test::stairsPlannerOptions("small"), test::stairsGaitOptions("small"));
  ASSERT_TRUE(w.plan.success) << w.plan.message;
  ASSERT_EQ(w.plan.size(), w.gait.samples.size());
  const ik::IkOptions tol;
  double max_p = 0, max_o = 0;
  const double lim_margin = test::limitStats(model, w.plan, 0.0).margin_rad;
  KinematicsData kin(model);
  double knee_diff = 0;
  for (std::size_t k = 0; k < w.plan.size(); ++k) {
    max_p = std::max(max_p, w.plan.max_position_error_m[k]);
    max_o = std::max(max_o, w.plan.max_orientation_error_rad[k]);
    // The planar model reproduces the solved knees (hip-pitch axis to the solved sole).
    const GaitSample& s = w.gait.samples[k];
    forwardKinematicsFixedFoot(model, w.plan.q[k], s.stance, s.sole(s.stance), kin);
    const Leg& leg = model.legs[index(s.stance)];
    const PlanarLeg p = planarLeg(kin.X_WB[leg.body[static_cast<int>(LegJoint::HipPitch)]].p, kin.X_WF[leg.sole_frame]);
    knee_diff = std::max(knee_diff, std::abs(p.knee_rad - w.plan.q[k](leg.body[static_cast<int>(LegJoint::KneePitch)] - 1)));
  }
  EXPECT_LE(max_p, tol.position_tolerance_m);
  EXPECT_LE(max_o, tol.orientation_tolerance_rad);
  EXPECT_GT(lim_margin, 0.0);
  EXPECT_LT(knee_diff, 1e-6);
  const WalkDynamics d = walkDynamics(model, w.limits, w.gait, w.plan);
  double min_zmp = 1e9, t_zmp = 0;
  int outside = 0;
  for (std::size_t k = 0; k < d.support_margin_m.size(); ++k) {
    if (d.support_margin_m[k] < 0) ++outside;
    if (d.support_margin_m[k] < min_zmp) min_zmp = d.support_margin_m[k], t_zmp = w.gait.samples[k].t_s;
  }
  std::printf("small_stairs: %zu samples, max residual %.3f mm / %.3f mrad, min joint-limit margin %.4f rad, "
              "true ZMP: min margin %.2f mm (t = %.3f s), %d samples outside\n",
              w.plan.size(), max_p * 1e3, max_o * 1e3, lim_margin, min_zmp * 1e3, t_zmp, outside);
}

}  // namespace
}  // namespace walk::gait
