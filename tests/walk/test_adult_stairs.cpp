// Adult robot, 3 stairs of 15 cm up and down (scenarios/plans/adult_stairs.yaml): the planar leg
// geometry that chooses the gait (docs/FOOTSTEP_PLAN.md, "Adult stairs: geometry") and a scratch
// driver for plan / option variants (gait -> IK -> multibody ZMP filter).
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
#include "adult_stairs_options.hpp"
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
PlanarLeg planarLeg(const Eigen::Vector3d& p_WHip, const Pose& X_WSole) { return test::planarLeg(test::kAdultLeg, p_WHip, X_WSole); }

using test::adultStairsFilterOptions;
using test::adultStairsGaitOptions;
using test::adultStairsPlannerOptions;
using test::LimitStats;
using test::limitStats;

// Which bodies move the true ZMP away from the COG's point-mass ZMP: at the `count` worst true-ZMP
// samples (at least 40 samples apart), each body group's share of the centroidal moment of the
// inertial forces, divided by the vertical ground force (so in metres of ZMP shift):
//   orbital  m_i [(c_i - c) x (a_i - a_c)] (the links' accelerations relative to the COG's),
//   spin     R_i I_i R_i^T alpha_i (finite differences of the body orientations),
// with c, a_c the COG and its acceleration (central differences of the FK, as walkDynamics).
// The groups: left/right leg (hip, knee, ankle joints), left/right arm (every other l_/r_ joint),
// torso (the pelvis and the waist).
void printZmpContributions(const Model& model, const test::Walk& w, int count) {
  const WalkDynamics d = walkDynamics(model, w.limits, w.gait, w.plan);
  const char* names[5] = {"l_leg", "r_leg", "l_arm", "r_arm", "torso"};
  std::vector<int> group(model.bodies.size(), 4);
  for (std::size_t b = 1; b < model.bodies.size(); ++b) {
    const std::string& jn = model.bodies[b].joint_name;
    const bool leg = jn.find("hip") != std::string::npos || jn.find("knee") != std::string::npos ||
                     jn.find("ankle") != std::string::npos;
    if (jn.rfind("l_", 0) == 0) group[b] = leg ? 0 : 2;
    if (jn.rfind("r_", 0) == 0) group[b] = leg ? 1 : 3;
  }
  std::vector<std::size_t> order(d.support_margin_m.size());
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d.support_margin_m[a] < d.support_margin_m[b]; });
  std::vector<std::size_t> shown;
  KinematicsData kin[3] = {KinematicsData(model), KinematicsData(model), KinematicsData(model)};
  const double dt = w.plan.dt_s, M = [&] { double m = 0; for (const Body& b : model.bodies) m += b.mass_kg; return m; }();
  for (std::size_t k : order) {
    if (static_cast<int>(shown.size()) >= count) break;
    bool near = false;
    for (std::size_t s : shown) near = near || (k > s ? k - s : s - k) < 40;
    if (near || k < 1 || k + 1 >= w.plan.size()) continue;
    shown.push_back(k);
    for (int j = 0; j < 3; ++j)
      forwardKinematicsFixedFoot(model, w.plan.q[k - 1 + j], w.plan.stance[k], w.plan.X_WStance[k], kin[j]);
    const Eigen::Vector3d c = kin[1].p_WCog, a_c = (kin[2].p_WCog - 2.0 * c + kin[0].p_WCog) / (dt * dt);
    const double F = M * (9.81 + a_c.z());
    Eigen::Vector3d orb[5], spin[5];
    for (int g = 0; g < 5; ++g) orb[g].setZero(), spin[g].setZero();
    for (std::size_t b = 0; b < model.bodies.size(); ++b) {
      const Body& body = model.bodies[b];
      const Eigen::Vector3d a = (kin[2].p_WBcom[b] - 2.0 * kin[1].p_WBcom[b] + kin[0].p_WBcom[b]) / (dt * dt);
      orb[group[b]] += body.mass_kg * (kin[1].p_WBcom[b] - c).cross(a - a_c);
      const Eigen::Vector3d alpha =
          (rotationError(kin[2].X_WB[b].R, kin[1].X_WB[b].R) - rotationError(kin[1].X_WB[b].R, kin[0].X_WB[b].R)) / (dt * dt);
      spin[group[b]] += kin[1].X_WB[b].R * body.I_Com_B * kin[1].X_WB[b].R.transpose() * alpha;
    }
    const GaitSample& s = w.gait.samples[k];
    const Eigen::Vector2d e = d.p_WZmp[k].head<2>() - s.p_WZmpRef.head<2>();
    std::printf("t = %.3f s (sample %zu) %s step %d stance %s heel lift l %.3f r %.3f: true-ZMP margin %.1f mm, "
                "reference margin %.1f mm, true - reference (%.1f, %.1f) mm, COG accel (%.2f, %.2f, %.2f) m/s^2\n",
                s.t_s, k, supportPhaseName(s.phase), s.step, sideName(s.stance), s.heel_lift_rad[0], s.heel_lift_rad[1],
                d.support_margin_m[k] * 1e3, supportPolygonMargin(w.limits, s, s.p_WZmpRef.head<2>()) * 1e3, e.x() * 1e3,
                e.y() * 1e3, a_c.x(), a_c.y(), a_c.z());
    // The rate n of the centroidal angular momentum moves the ZMP by (-n_y, n_x) / F from the
    // point-mass ZMP c - (c_z - p_z) a_c / (g + a_cz).
    for (int g = 0; g < 5; ++g)
      std::printf("    %-5s orbital dx %7.1f dy %7.1f mm, spin dx %7.1f dy %7.1f mm\n", names[g], -orb[g].y() / F * 1e3,
                  orb[g].x() / F * 1e3, -spin[g].y() / F * 1e3, spin[g].x() / F * 1e3);
  }
}

// Scratch driver (prints, asserts nothing): the gait -> IK -> multibody ZMP filter pipeline on a
// plan copy with options from the environment; `--gtest_also_run_disabled_tests
// --gtest_filter='AdultStairs.DISABLED_ScratchDriver'`.
//   AS_STAIRS_ONLY=1 (start from test::stairs{Gait,Planner}Options instead of adultStairs*)
//   ADULT_STAIRS_PLAN=path  ADULT_STAIRS_CSV=ik.csv  AS_NOFILTER=1 (pass 0 only)
//   AS_HL=min_behind,lift_off,peak,dsp_fraction,peak_fraction,end_fraction
//   AS_HLZ=min_dsp_lift_s (HeelLiftOptions::after_zmp_passes_toe on)
//   AS_ACCEL=1 (joint accelerations at the worst true-ZMP samples)
//   AS_POSTURE=gain,waist_pitch_weight,other_weight (IkOptions::posture_gain / posture_weights)
//   AS_ZL=toe_cross_fraction,margin_m,min_behind_fraction,min_drop_m (ZmpShiftOptions toe-line crossing)
//   AS_HLM=toe_line_margin_m (HeelLiftOptions, with AS_HLZ)
//   AS_COG=step_down_over_higher_foot,reach_cap_fraction,landing_descent_in_ssp  AS_RISE=rise_fraction
//   AS_LOCK=shoulder,elbow,wrist (lock every joint whose name contains one of them)  AS_HANDS=1 (hand tasks)
//   AS_LZ=0|1 (the z angular-momentum row)  AS_FILTER=max_passes,gain,target_inset_m,min_improvement_m,max_shift_m,stop_margin_m
//   AS_PW=ankle_pitch:0.3,... (posture weight of the joints whose names contain the substring)
//   AS_BODIES=n (each body group's share of the true-ZMP shift at the n worst samples, printZmpContributions)
TEST(AdultStairs, DISABLED_ScratchDriver) {
  const Model& model = robot("adult");
  const char* plan_env = std::getenv("ADULT_STAIRS_PLAN");
  const FootstepPlan fp = loadFootstepPlan(plan_env ? plan_env : test::planPath("adult_stairs.yaml"));
  GaitOptions go = std::getenv("AS_STAIRS_ONLY") ? test::stairsGaitOptions("adult") : adultStairsGaitOptions();
  if (const char* hl = std::getenv("AS_HL")) {
    std::sscanf(hl, "%lf,%lf,%lf,%lf,%lf,%lf", &go.heel_lift.min_behind_fraction, &go.heel_lift.lift_off_pitch_rad,
                &go.heel_lift.peak_pitch_rad, &go.heel_lift.dsp_fraction, &go.heel_lift.peak_fraction,
                &go.heel_lift.end_fraction);
  }
  if (const char* c = std::getenv("AS_COG")) {
    int hi = 0, ld = 0;
    std::sscanf(c, "%d,%lf,%d", &hi, &go.cog_height.reach_cap_fraction, &ld);
    go.cog_height.landing_descent_in_ssp = ld != 0;
    go.cog_height.step_down_over_higher_foot = hi != 0;
  }
  if (const char* z = std::getenv("AS_HLZ")) {  // after_zmp_passes_toe,min_dsp_lift_s
    go.heel_lift.after_zmp_passes_toe = true;
    std::sscanf(z, "%lf", &go.heel_lift.min_dsp_lift_s);
  }
  if (const char* rf = std::getenv("AS_RISE")) go.swing.rise_fraction = std::atof(rf);
  if (const char* zl = std::getenv("AS_ZL")) {  // toe_cross_fraction,margin,min_behind,min_drop
    std::sscanf(zl, "%lf,%lf,%lf,%lf", &go.zmp_shift.toe_cross_fraction, &go.zmp_shift.toe_cross_margin_m,
                &go.zmp_shift.toe_cross_min_behind_fraction, &go.zmp_shift.toe_cross_min_drop_m);
  }
  if (const char* tm = std::getenv("AS_HLM")) go.heel_lift.toe_line_margin_m = std::atof(tm);
  WalkPlannerOptions po =
      std::getenv("AS_STAIRS_ONLY") ? test::stairsPlannerOptions("adult") : adultStairsPlannerOptions(model);
  if (const char* pg = std::getenv("AS_POSTURE")) {  // gain,waist_pitch_weight,other_weight
    double gain = 0, ww = 1, other = 0;
    std::sscanf(pg, "%lf,%lf,%lf", &gain, &ww, &other);
    po.ik.posture_gain = gain;
    po.ik.posture_weights = Eigen::VectorXd::Constant(model.nq(), other);
    po.ik.posture_weights(qIndex(model, "waist_pitch")) = ww;
  }
  if (const char* lk = std::getenv("AS_LOCK")) {  // substrings of joint names to lock, e.g. "shoulder,elbow,wrist"
    const std::string names = lk;
    for (int i = 0; i < model.nq(); ++i) {
      const std::string& jn = model.bodies[Model::bodyOfQ(i)].joint_name;
      std::size_t b = 0;
      while (b < names.size()) {
        std::size_t e = names.find(',', b);
        if (e == std::string::npos) e = names.size();
        if (e > b && jn.find(names.substr(b, e - b)) != std::string::npos) {
          if (std::find(po.ik.locked_joints.begin(), po.ik.locked_joints.end(), i) == po.ik.locked_joints.end())
            po.ik.locked_joints.push_back(i);
        }
        b = e + 1;
      }
    }
  }
  if (const char* pw = std::getenv("AS_PW")) {  // substring:weight,... (posture weight of the matching joints)
    std::string list = pw;
    std::size_t b = 0;
    while (b < list.size()) {
      std::size_t e = list.find(',', b);
      if (e == std::string::npos) e = list.size();
      const std::string item = list.substr(b, e - b);
      const std::size_t colon = item.find(':');
      if (colon != std::string::npos) {
        if (po.ik.posture_weights.size() != model.nq()) po.ik.posture_weights = Eigen::VectorXd::Ones(model.nq());
        for (int i = 0; i < model.nq(); ++i)
          if (model.bodies[Model::bodyOfQ(i)].joint_name.find(item.substr(0, colon)) != std::string::npos)
            po.ik.posture_weights(i) = std::atof(item.c_str() + colon + 1);
      }
      b = e + 1;
    }
  }
  if (std::getenv("AS_HANDS")) po.limb_frames = {"l_hand", "r_hand"};
  if (const char* lz = std::getenv("AS_LZ")) po.angular_momentum_task = std::atoi(lz) != 0;
  ZmpDynamicsFilterOptions fo = adultStairsFilterOptions();
  if (std::getenv("AS_NOFILTER")) fo.max_passes = 0;
  if (const char* f = std::getenv("AS_FILTER")) {  // max_passes,gain,target_inset_m,min_improvement_m,max_shift_m,stop_margin_m
    std::sscanf(f, "%d,%lf,%lf,%lf,%lf,%lf", &fo.max_passes, &fo.gain, &fo.target_inset_m, &fo.min_improvement_m,
                &fo.max_shift_m, &fo.stop_margin_m);
  }
  const test::Walk w = test::runFilteredWalk(model, fp, po, go, fo);
  test::printFilterPasses("adult_stairs", w);
  std::printf("samples %zu of %zu: %s\n", w.plan.size(), w.gait.samples.size(), w.plan.message.c_str());
  if (w.plan.success) {
    double max_p = 0, max_o = 0;
    for (std::size_t k = 0; k < w.plan.size(); ++k) {
      max_p = std::max(max_p, w.plan.max_position_error_m[k]);
      max_o = std::max(max_o, w.plan.max_orientation_error_rad[k]);
    }
    const LimitStats ls = limitStats(model, w.plan, 0.02);
    double max_acc = 0;
    for (std::size_t k = 1; k + 1 < w.plan.size(); ++k)
      max_acc = std::max(max_acc, ((w.plan.q[k + 1] - 2.0 * w.plan.q[k] + w.plan.q[k - 1]) / (w.plan.dt_s * w.plan.dt_s))
                                      .cwiseAbs().maxCoeff());
    std::printf("max residual %.3f mm / %.3f mrad, min joint-limit margin %.4f rad (%s, t = %.3f s), %d samples "
                "within 0.02 rad of a limit, max |q_ddot| %.1f rad/s^2\n",
                max_p * 1e3, max_o * 1e3, ls.margin_rad, model.bodies[Model::bodyOfQ(ls.joint)].joint_name.c_str(),
                w.gait.samples[ls.sample].t_s, ls.samples_near, max_acc);
  }
  if (w.plan.success && std::getenv("AS_ACCEL")) {  // the largest joint accelerations at the worst true-ZMP samples
    const WalkDynamics d = walkDynamics(model, w.limits, w.gait, w.plan);
    std::vector<std::size_t> order(d.support_margin_m.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = k;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return d.support_margin_m[a] < d.support_margin_m[b]; });
    std::vector<std::size_t> shown;
    for (std::size_t k : order) {
      if (shown.size() >= 6 || d.support_margin_m[k] >= 0) break;
      bool near = false;
      for (std::size_t s : shown) near = near || (k > s ? k - s : s - k) < 40;
      if (near || k < 1 || k + 1 >= w.plan.size()) continue;
      shown.push_back(k);
      const Eigen::VectorXd a = (w.plan.q[k + 1] - 2.0 * w.plan.q[k] + w.plan.q[k - 1]) / (w.plan.dt_s * w.plan.dt_s);
      std::printf("t = %.3f s margin %.1f mm:", w.gait.samples[k].t_s, d.support_margin_m[k] * 1e3);
      std::vector<int> idx(static_cast<std::size_t>(model.nq()));
      for (int i = 0; i < model.nq(); ++i) idx[static_cast<std::size_t>(i)] = i;
      std::sort(idx.begin(), idx.end(), [&](int x, int y) { return std::abs(a(x)) > std::abs(a(y)); });
      for (int j = 0; j < 4; ++j)
        std::printf(" %s %.0f (q %.3f)", model.bodies[Model::bodyOfQ(idx[static_cast<std::size_t>(j)])].joint_name.c_str(),
                    a(idx[static_cast<std::size_t>(j)]), w.plan.q[k](idx[static_cast<std::size_t>(j)]));
      std::printf("\n");
    }
  }
  if (w.plan.success && std::getenv("AS_BODIES")) printZmpContributions(model, w, std::atoi(std::getenv("AS_BODIES")));
  if (const char* csv = std::getenv("ADULT_STAIRS_CSV")) test::dumpStairsWalk(model, test::kAdultLeg, w, csv);
}


// --- Feasibility of the stairs from the planar leg (meshes/adult/adult.urdf).

TEST(AdultStairsGeometry, PlanarLegMatchesTheUrdf) {
  const GaitLimits L = gaitLimitsFromModel(robot("adult"));
  EXPECT_NEAR(L.leg_length_m, 0.72, 1e-9);  // 0.32 + 0.32 + 0.08 (hip-pitch axis to sole)
  EXPECT_NEAR(L.foot_min_S.x(), -0.09, 1e-3);
  EXPECT_NEAR(L.foot_max_S.x(), 0.15, 1e-3);
  const PlanarLeg crouch = planarLeg(Eigen::Vector3d(0, 0, 0.655), flatSole(0, 0));
  EXPECT_NEAR(crouch.knee_rad, 2 * std::acos(0.575 / 0.64), 1e-9);
  EXPECT_NEAR(crouch.ankle_pitch_rad, -std::acos(0.575 / 0.64), 1e-9);
}

// Both feet in a DSP across a riser (trailing sole at 0, the other `spacing` ahead and `rise`
// higher (up) or lower (down)): over the hip positions x 0..0.30 m ahead of the trailing sole,
// z 0.40..0.70 m above the higher sole (10 mm x 5 mm grid), the largest limit margin of the worse
// leg (hip-to-sole <= 0.97 x leg length) and how many x columns have a feasible cell.
test::DspRoom dspRoom(double spacing, double rise_m, double heel_pitch_rad) {
  const GaitLimits L = gaitLimitsFromModel(robot("adult"));
  const Pose trailing = heelLiftPose(flatSole(0, 0), heel_pitch_rad, L.foot_max_S.x());
  const test::HipGrid grid{0.0, 0.01, 31, 0.40 + std::max(0.0, rise_m), 0.005, 61};
  return test::dspRoom(test::kAdultLeg, grid, trailing, flatSole(spacing, rise_m), 0.97 * L.leg_length_m);
}

// Going up, flat feet leave room everywhere (0.55 rad); going down, flat feet leave room at only
// 11-12 of 31 hip columns, at most 0.145 rad from a limit, the hip ~0.50 m over the upper sole;
// the upper heel lifted 0.3 rad opens every column with three times the margin.
TEST(AdultStairsGeometry, AStepDownDspNeedsTheTrailingHeelLifted) {
  for (double spacing : {0.245, 0.27}) {
    const test::DspRoom up = dspRoom(spacing, 0.15, 0.0), flat = dspRoom(spacing, -0.15, 0.0), lifted = dspRoom(spacing, -0.15, 0.3);
    std::printf("DSP across a 15 cm riser, soles %.3f m apart: up, flat feet %d of 31 hip columns, best margin %.3f rad; "
                "down, flat %d columns, best %.3f rad; down, upper heel lifted 0.3 rad: %d columns, best %.3f rad\n",
                spacing, up.columns, up.best_margin_rad, flat.columns, flat.best_margin_rad, lifted.columns,
                lifted.best_margin_rad);
    EXPECT_GE(up.columns, 30);
    EXPECT_GT(up.best_margin_rad, 0.5);
    EXPECT_LT(flat.columns, 16);
    EXPECT_LT(flat.best_margin_rad, 0.16);
    EXPECT_EQ(lifted.columns, 31);
    EXPECT_GT(lifted.best_margin_rad, 2.5 * flat.best_margin_rad);
  }
}

// The leading step down: the stance (upper) leg lowers the hip so that the landing leg reaches
// the lower tread 0.27 m ahead and 0.15 m down. With the landing leg at 0.96 x leg length, the
// hip at x e ahead of the upper sole is sqrt(0.691^2 - (0.27 - e)^2) above the lower sole; the
// upper ankle is then within ~0.15 rad of -1 for every e from -0.03 to +0.06 m (and worse the
// further forward), which is why that SSP and the DSP after it take longer (more heel-lift time).
TEST(AdultStairsGeometry, TheLeadingStepDownBendsTheUpperAnkleNearItsLimit) {
  const double reach = 0.96 * 0.72;
  double prev = 1.0;
  for (double e = -0.03; e <= 0.0601; e += 0.01) {
    const double d = 0.27 - e;
    const double h = std::sqrt(reach * reach - d * d) - 0.15;  // above the upper sole
    const PlanarLeg up = planarLeg(Eigen::Vector3d(e, 0, h), flatSole(0, 0));
    EXPECT_LT(up.ankle_pitch_rad, -0.8) << e;
    EXPECT_LT(up.ankle_pitch_rad, prev) << e;  // further forward, closer to the limit
    prev = up.ankle_pitch_rad;
  }
}

// A swing foot raised flat 0.19 m (riser + swing height) while the hip is 0.61 m above the
// stance sole: straight under the hip the ankle needs ~-0.98 rad (the knee half-bend); 0.1 m
// ahead of the hip, 0.29 rad less.
TEST(AdultStairsGeometry, ASwingFootRaisedUnderTheHipNeedsTheWholeAnkleRange) {
  const PlanarLeg under = planarLeg(Eigen::Vector3d(0, 0, 0.61), flatSole(0, 0.19));
  const PlanarLeg ahead = planarLeg(Eigen::Vector3d(0, 0, 0.61), flatSole(0.10, 0.19));
  EXPECT_LT(under.ankle_pitch_rad, -0.95);
  EXPECT_GT(ahead.ankle_pitch_rad, under.ankle_pitch_rad + 0.25);
}

// The swing foot's rectangle (corners, edge midpoints) above the stairs at every SSP sample.
TEST(AdultStairs, GaitClearsTheStairEdges) {
  const Model& model = robot("adult");
  const FootstepPlan fp = loadFootstepPlan(test::planPath("adult_stairs.yaml"));
  const GaitLimits L = gaitLimitsFromModel(model);
  const GaitTrajectory g = GaitGenerator(L, adultStairsGaitOptions()).generate(fp);
  double min_clearance = 1e9, t_min = 0, x_min = 0, fx_min = 0;
  for (const GaitSample& s : g.samples) {
    if (s.phase != SupportPhase::ssp) continue;
    const Side sw = otherSide(s.stance);
    const Eigen::Vector2d lo = L.footMin(sw), hi = L.footMax(sw);
    for (double fx : {0.0, 0.5, 1.0})
      for (double fy : {0.0, 0.5, 1.0}) {
        const Eigen::Vector3d c = s.sole(sw) * Eigen::Vector3d(lo.x() + fx * (hi.x() - lo.x()), lo.y() + fy * (hi.y() - lo.y()), 0.0);
        const double cl = c.z() - fp.terrain.groundHeight(c.x(), c.y());
        if (cl < min_clearance) min_clearance = cl, t_min = s.t_s, x_min = c.x(), fx_min = fx;
      }
  }
  std::printf("min swing clearance %.4f m at t = %.3f s, x = %.4f m (foot fraction %.1f)\n", min_clearance, t_min, x_min, fx_min);
  EXPECT_GE(min_clearance, -1e-6);
}

// Issue 4 on the adult stairs: every sample solved within the IK tolerances, no joint within
// 0.02 rad of a limit, no joint-acceleration spike (central differences, as walkDynamics), and
// after the multibody ZMP filter the true ZMP inside the support polygon at every sample
// (docs/IK.md, "Adult stairs: where the true ZMP left").
TEST(AdultStairs, EverySampleSolvedOffTheLimits) {
  const Model& model = robot("adult");
  const FootstepPlan fp = loadFootstepPlan(test::planPath("adult_stairs.yaml"));
  const test::Walk w = test::runFilteredWalk(model, fp, adultStairsPlannerOptions(model), adultStairsGaitOptions(),
                                             adultStairsFilterOptions());
  test::printFilterPasses("adult_stairs", w);
  ASSERT_TRUE(w.plan.success) << w.plan.message;
  ASSERT_EQ(w.plan.size(), w.gait.samples.size());
  const ik::IkOptions tol;
  double max_p = 0, max_o = 0, max_acc = 0;
  int acc_joint = 0;
  std::size_t acc_k = 0;
  for (std::size_t k = 0; k < w.plan.size(); ++k) {
    max_p = std::max(max_p, w.plan.max_position_error_m[k]);
    max_o = std::max(max_o, w.plan.max_orientation_error_rad[k]);
    if (k == 0 || k + 1 == w.plan.size()) continue;
    const Eigen::VectorXd a = (w.plan.q[k + 1] - 2.0 * w.plan.q[k] + w.plan.q[k - 1]) / (w.plan.dt_s * w.plan.dt_s);
    int i = 0;
    const double m = a.cwiseAbs().maxCoeff(&i);
    if (m > max_acc) max_acc = m, acc_joint = i, acc_k = k;
  }
  const LimitStats ls = limitStats(model, w.plan, 0.02);
  EXPECT_LE(max_p, tol.position_tolerance_m);
  EXPECT_LE(max_o, tol.orientation_tolerance_rad);
  EXPECT_EQ(ls.samples_near, 0);
  EXPECT_GT(ls.margin_rad, 0.02);
  EXPECT_LT(max_acc, 150.0);  // thousands with test::stairs*Options
  EXPECT_GT(w.filter_passes[static_cast<std::size_t>(w.best_pass)].min_margin_m, 0.0);
  std::printf("adult_stairs: %zu samples, max residual %.3f mm / %.3f mrad, min joint-limit margin %.4f rad (%s, "
              "t = %.3f s), max |q_ddot| %.1f rad/s^2 (%s, t = %.3f s), true ZMP min margin %.2f mm (best pass %d)\n",
              w.plan.size(), max_p * 1e3, max_o * 1e3, ls.margin_rad,
              model.bodies[Model::bodyOfQ(ls.joint)].joint_name.c_str(), w.gait.samples[ls.sample].t_s, max_acc,
              model.bodies[Model::bodyOfQ(acc_joint)].joint_name.c_str(), w.gait.samples[acc_k].t_s,
              w.filter_passes[static_cast<std::size_t>(w.best_pass)].min_margin_m * 1e3, w.best_pass);
}

// The toe-line crossing of the closed loop's toe-roll stairs gait (closedLoopToeRollStairsGaitOptions)
// acts only where the trailing sole is above or below the next stance sole
// (ZmpShiftOptions::toe_cross_min_height_change_m): on the adult's flat 0.2 m steps (more than half a
// foot length, where it would otherwise fire) the ZMP reference is the one without it; on the
// stairs (every trailing foot 15 cm above or below) it is the one with the crossing everywhere.
TEST(AdultStairs, ToeLineCrossingOnlyWhereTheGroundSteps) {
  const GaitLimits L = gaitLimitsFromModel(robot("adult"));
  const GaitOptions with = closedLoopToeRollStairsGaitOptions("adult");
  GaitOptions without = with;
  without.zmp_shift.toe_cross_fraction = 0.0;
  GaitOptions everywhere = with;
  everywhere.zmp_shift.toe_cross_min_height_change_m = 0.0;
  auto maxDifference = [&](const std::string& plan, const GaitOptions& a, const GaitOptions& b) {
    const FootstepPlan fp = loadFootstepPlan(test::planPath(plan));
    const GaitTrajectory ga = GaitGenerator(L, a).generate(fp), gb = GaitGenerator(L, b).generate(fp);
    EXPECT_EQ(ga.samples.size(), gb.samples.size());
    double d = 0.0;
    for (std::size_t k = 0; k < std::min(ga.samples.size(), gb.samples.size()); ++k)
      d = std::max(d, (ga.samples[k].p_WZmpRef - gb.samples[k].p_WZmpRef).norm());
    return d;
  };
  EXPECT_LT(maxDifference("adult_flat_10.yaml", with, without), 1e-12);
  EXPECT_GT(maxDifference("adult_flat_10.yaml", everywhere, without), 0.01);  // it would fire there
  // On the stairs every crossing stays. Without them the legs do not reach at the stairs' COG
  // height: the gait either refuses the plan (PlanError) or lowers the COG for reach somewhere
  // (GaitGenerator's reach passes), never plans the same COG path.
  EXPECT_LT(maxDifference("adult_stairs.yaml", with, everywhere), 1e-12);
  const FootstepPlan stairs = loadFootstepPlan(test::planPath("adult_stairs.yaml"));
  const GaitTrajectory g_with = GaitGenerator(L, with).generate(stairs);
  try {
    const GaitTrajectory g_without = GaitGenerator(L, without).generate(stairs);
    double lowered_m = 0.0;
    for (std::size_t k = 0; k < std::min(g_with.samples.size(), g_without.samples.size()); ++k)
      lowered_m = std::max(lowered_m, g_with.samples[k].p_WCog.z() - g_without.samples[k].p_WCog.z());
    EXPECT_GT(lowered_m, 1e-3) << "without the toe-line crossings the COG must be lowered for reach";
  } catch (const PlanError&) {
  }
}

}  // namespace
}  // namespace walk::gait
