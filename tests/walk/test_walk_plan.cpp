// Must-show results of issue 4 on whole walks: gait generator -> walk planner (IK at every 5 ms
// sample) -> Newton-Euler of the whole-body motion.
#include <gtest/gtest.h>

#include <ostream>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "walk/ik/whole_body_ik.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "adult_stairs_options.hpp"
#include "walk_test_helpers.hpp"

namespace walk::gait {
namespace {

using test::robot;

// Every joint inside its limits at every sample; returns the smallest distance to a limit.
double expectInsideLimits(const Model& model, const WalkPlan& plan) {
  int bad = 0;
  double margin = 1e9;
  for (std::size_t k = 0; k < plan.size(); ++k)
    for (int i = 0; i < model.nq(); ++i) {
      const JointLimits& lim = model.bodies[Model::bodyOfQ(i)].limits;
      margin = std::min({margin, plan.q[k](i) - lim.q_min_rad, lim.q_max_rad - plan.q[k](i)});
      if (plan.q[k](i) < lim.q_min_rad || plan.q[k](i) > lim.q_max_rad) {
        if (bad++ < 5)
          ADD_FAILURE() << "sample " << k << ": " << model.bodies[Model::bodyOfQ(i)].joint_name << " = " << plan.q[k](i);
      }
    }
  EXPECT_EQ(bad, 0);
  return margin;
}

// Hip-pitch axis to sole distance of each leg at sample k (a diagnostic when a sample fails).
std::string legReach(const Model& model, const WalkPlan& plan, const GaitTrajectory& gait, std::size_t k) {
  KinematicsData kin(model);
  const GaitSample& s = gait.samples[k];
  forwardKinematicsFixedFoot(model, plan.q[k], s.stance, s.sole(s.stance), kin);
  std::string out;
  for (Side side : {Side::Left, Side::Right}) {
    const Leg& leg = model.legs[index(side)];
    const double d = (kin.X_WB[leg.body[static_cast<int>(LegJoint::HipPitch)]].p - s.sole(side).p).norm();
    out += std::string(" ") + sideName(side) + " hip-to-sole target " + std::to_string(d) + " m;";
  }
  for (int i = 0; i < model.nq(); ++i) {
    const Body& b = model.bodies[Model::bodyOfQ(i)];
    const double m = std::min(plan.q[k](i) - b.limits.q_min_rad, b.limits.q_max_rad - plan.q[k](i));
    if (m < 0.02) out += " " + b.joint_name + " = " + std::to_string(plan.q[k](i)) + " rad (" + std::to_string(m) + " from its limit);";
  }
  return out;
}

// Independent check of every sample by forward kinematics: soles and COG at the gait's targets.
void expectTasksMet(const Model& model, const GaitTrajectory& gait, const WalkPlan& plan, double tol_m) {
  KinematicsData kin(model);
  double worst = 0.0;
  for (std::size_t k = 0; k < plan.size(); ++k) {
    const GaitSample& s = gait.samples[k];
    forwardKinematicsFixedFoot(model, plan.q[k], s.stance, s.sole(s.stance), kin);
    const Side sw = otherSide(s.stance);
    worst = std::max(worst, (kin.X_WF[model.legs[index(sw)].sole_frame].p - s.sole(sw).p).norm());
    worst = std::max(worst, (kin.p_WCog - s.p_WCog).norm());
    EXPECT_LT(rotationError(s.sole(sw).R, kin.X_WF[model.legs[index(sw)].sole_frame].R).norm(), 1e-3) << k;
  }
  EXPECT_LE(worst, tol_m);
}

// Where the true ZMP is worst (a diagnostic when it is outside): the three largest joint
// accelerations of the plan (central differences, as walkDynamics) and the swing sole target's
// linear and angular accelerations (second differences of the gait's targets).
std::string accelerationsAt(const Model& model, const WalkPlan& plan, const GaitTrajectory& gait, std::size_t k) {
  if (plan.size() < 3) return {};
  const std::size_t c = std::clamp<std::size_t>(k, 1, plan.size() - 2);
  const double dt = plan.dt_s;
  const Eigen::VectorXd q_ddot = (plan.q[c + 1] - 2.0 * plan.q[c] + plan.q[c - 1]) / (dt * dt);
  std::vector<int> order(static_cast<std::size_t>(model.nq()));
  for (int i = 0; i < model.nq(); ++i) order[static_cast<std::size_t>(i)] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return std::abs(q_ddot(a)) > std::abs(q_ddot(b)); });
  std::string out = " joint accelerations:";
  char buf[160];
  for (std::size_t j = 0; j < 3 && j < order.size(); ++j) {
    const int i = order[j];
    std::snprintf(buf, sizeof buf, " %s %.0f rad/s^2 (q %.3f rad);", model.bodies[Model::bodyOfQ(i)].joint_name.c_str(),
                  q_ddot(i), plan.q[c](i));
    out += buf;
  }
  const Side sw = otherSide(gait.samples[c].stance);
  const Pose &a = gait.samples[c - 1].sole(sw), &b = gait.samples[c].sole(sw), &d = gait.samples[c + 1].sole(sw);
  const Eigen::Vector3d acc = (d.p - 2.0 * b.p + a.p) / (dt * dt);
  const Eigen::Vector3d alpha = (rotationError(d.R, b.R) - rotationError(b.R, a.R)) / (dt * dt);
  std::snprintf(buf, sizeof buf, " %s swing-sole target: %.1f m/s^2, %.1f rad/s^2", sideName(sw), acc.norm(), alpha.norm());
  return out + buf;
}

struct WalkCase {
  std::string name, robot, plan_file;
  // flat: the defaults; terrain: test::terrainGaitOptions (heel lift, slope-following swing);
  // stairs: test::stairs{Gait,Planner}Options (COG over the higher foot at a step down, no L_z row);
  // adult_stairs: test::adultStairs{Gait,Planner,Filter}Options (adult_stairs_options.hpp).
  enum class Setup { flat, terrain, stairs, adult_stairs } setup = Setup::flat;
  friend void PrintTo(const WalkCase& c, std::ostream* os) { *os << c.name << " (" << c.plan_file << ")"; }
};

class EveryWalk : public ::testing::TestWithParam<WalkCase> {};

TEST_P(EveryWalk, EverySampleMeetsTheTasksInsideTheLimitsWithTheTrueZmpInsideTheSupport) {
  const WalkCase& c = GetParam();
  const Model& model = robot(c.robot);
  const FootstepPlan fp = loadFootstepPlan(test::planPath(c.plan_file));
  // The multibody ZMP filter (zmp_dynamics_filter.hpp) on every walk; it stops at pass 0 when
  // the true ZMP is already inside with its margin (the flat walks).
  const bool stairs = c.setup == WalkCase::Setup::stairs;
  const bool adult_stairs = c.setup == WalkCase::Setup::adult_stairs;
  const GaitOptions gait_options = adult_stairs                             ? test::adultStairsGaitOptions()
                                   : stairs                                 ? test::stairsGaitOptions(c.robot)
                                   : c.setup == WalkCase::Setup::terrain ? test::terrainGaitOptions(c.robot)
                                                                          : GaitOptions{};
  const WalkPlannerOptions planner_options = adult_stairs ? test::adultStairsPlannerOptions(model)
                                             : stairs     ? test::stairsPlannerOptions(c.robot)
                                                          : test::walkOptionsFor(c.robot);
  const test::Walk w = test::runFilteredWalk(model, fp, planner_options, gait_options,
                                             adult_stairs ? test::adultStairsFilterOptions() : ZmpDynamicsFilterOptions{});
  test::printFilterPasses(c.name, w);
  ASSERT_TRUE(w.plan.success) << w.plan.message << legReach(model, w.plan, w.gait, w.plan.size() - 1);
  ASSERT_EQ(w.plan.size(), w.gait.samples.size());
  const ik::IkOptions tol;
  double max_p = 0.0, max_o = 0.0, max_m = 0.0;
  int max_it = 0;
  for (std::size_t k = 0; k < w.plan.size(); ++k) {
    max_p = std::max(max_p, w.plan.max_position_error_m[k]);
    max_o = std::max(max_o, w.plan.max_orientation_error_rad[k]);
    max_m = std::max(max_m, w.plan.momentum_error[k]);
    if (k > 0) max_it = std::max(max_it, w.plan.iterations[k]);
  }
  EXPECT_LE(max_p, tol.position_tolerance_m);
  EXPECT_LE(max_o, tol.orientation_tolerance_rad);
  EXPECT_LE(max_m, tol.momentum_tolerance);
  expectTasksMet(model, w.gait, w.plan, tol.position_tolerance_m);
  const double limit_margin = expectInsideLimits(model, w.plan);
  // True ZMP (Newton-Euler of the whole-body motion) inside the support polygon.
  const WalkDynamics d = walkDynamics(model, w.limits, w.gait, w.plan);  // recomputed, not the filter's
  double min_margin = 1e9;
  std::size_t worst = 0;
  for (std::size_t k = 0; k < d.p_WZmp.size(); ++k)
    if (d.support_margin_m[k] < min_margin) min_margin = d.support_margin_m[k], worst = k;
  std::printf("%s: %zu samples, max residual %.3g mm / %.3g mrad / %.3g kg m^2/s, max iterations/sample %d, "
              "min ZMP margin %.2f mm (sample %zu, t = %.3f s), min joint-limit margin %.4f rad\n",
              c.name.c_str(), w.plan.size(), max_p * 1e3, max_o * 1e3, max_m, max_it, min_margin * 1e3, worst,
              w.gait.samples[worst].t_s, limit_margin);
  EXPECT_GT(min_margin, 0.0) << "true ZMP leaves the support polygon at sample " << worst << " (t = "
                             << w.gait.samples[worst].t_s << " s, " << supportPhaseName(w.gait.samples[worst].phase)
                             << ");" << accelerationsAt(model, w.plan, w.gait, worst);
}

// Both robots on flat ground (the filter stops at pass 0); across the 10-degree slope with the
// heel lift and the slope-following swing (test::terrainGaitOptions), where the multibody ZMP
// filter brings the true ZMP inside (docs/IK.md, "Multibody ZMP filter"); the small robot up and
// down 3 stairs of 3 cm with the COG over the higher foot at a step down (test::stairsGaitOptions,
// docs/FOOTSTEP_PLAN.md, "Small stairs: geometry"); the adult up and down 3 stairs of 15 cm with the
// reference ZMP past the trailing toe line before that heel lifts, a posture objective on every
// joint and the damped filter (adult_stairs_options.hpp, docs/IK.md "Adult stairs: where the true
// ZMP left").
INSTANTIATE_TEST_SUITE_P(Walks, EveryWalk,
                         ::testing::Values(WalkCase{"small_flat", "small", "small_flat_10.yaml"},
                                           WalkCase{"adult_flat", "adult", "adult_flat_10.yaml"},
                                           WalkCase{"small_slope", "small", "small_slope_10deg.yaml", WalkCase::Setup::terrain},
                                           WalkCase{"adult_slope", "adult", "adult_slope_10deg.yaml", WalkCase::Setup::terrain},
                                           WalkCase{"small_stairs", "small", "small_stairs.yaml", WalkCase::Setup::stairs},
                                           WalkCase{"adult_stairs", "adult", "adult_stairs.yaml", WalkCase::Setup::adult_stairs}),
                         [](const auto& info) { return info.param.name; });

// Fig. 3-19: the z angular-momentum task, using the waist and the arms, reduces the yaw moment
// the ground exerts on the stance foot.
TEST(WalkPlan, AngularMomentumTaskHalvesTheStanceFootYawMoment) {
  const Model& model = robot("small");
  const FootstepPlan fp = loadFootstepPlan(test::planPath("small_flat_10.yaml"));
  double peak[2], rms[2];
  for (const bool on : {true, false}) {
    WalkPlannerOptions o;
    o.angular_momentum_task = on;
    o.limb_frames = {};  // arms free for the momentum task
    const test::Walk w = test::runWalk(model, fp, o);
    ASSERT_TRUE(w.plan.success) << w.plan.message;
    const WalkDynamics d = walkDynamics(model, w.limits, w.gait, w.plan);
    double p = 0.0, r = 0.0;
    for (double n_z : d.yaw_moment_Nm) p = std::max(p, std::abs(n_z)), r += n_z * n_z;
    peak[on ? 0 : 1] = p;
    rms[on ? 0 : 1] = std::sqrt(r / d.yaw_moment_Nm.size());
  }
  std::printf("stance-foot yaw moment: peak %.4f N m with L_z task, %.4f without (%.0f%% less); RMS %.4f vs %.4f "
              "(%.0f%% less)\n",
              peak[0], peak[1], 100.0 * (1.0 - peak[0] / peak[1]), rms[0], rms[1], 100.0 * (1.0 - rms[0] / rms[1]));
  EXPECT_LE(peak[0], 0.5 * peak[1]);
  EXPECT_LE(rms[0], 0.5 * rms[1]);
}

// The plan is produced much faster than the walk lasts (the benchmark WalkPlan10Steps/small
// measures it; here only that the whole walk is planned, every sample).
TEST(WalkPlan, PlansEverySampleOfTheGait) {
  const Model& model = robot("small");
  const test::Walk w = test::runWalk(model, loadFootstepPlan(test::planPath("small_flat_10.yaml")));
  ASSERT_TRUE(w.plan.success) << w.plan.message;
  EXPECT_EQ(w.plan.size(), w.gait.samples.size());
  for (std::size_t k = 1; k < w.plan.size(); ++k) EXPECT_EQ(w.plan.iterations[k], 1) << k;
}

}  // namespace
}  // namespace walk::gait
