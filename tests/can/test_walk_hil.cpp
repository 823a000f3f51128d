// Hardware in the loop (hil_walk.hpp): Table 7-4 through the CAN path for both shipped robots, and
// the same scenario with the simulated motors and with the CAN motors: their final footholds
// within 5 mm of each other.
#include <cstdio>

#include <gtest/gtest.h>

#include "hil_walk.hpp"

namespace walk::can {
namespace {

using test::HilResult;
using test::Motors;
using test::walkScenario;

void print(const char* title, const HilResult& r) {
  std::printf("%s: %d cycles, t_end %.3f s, fell %d (%s), finished %d, controller failed %d (%s), safe stop %d (%s)\n", title, r.cycles, r.t_end_s, r.fell,
              r.fall_text.c_str(), r.finished, r.controller_failed, r.controller_error.c_str(), r.safe_stopped, r.alarm.c_str());
  std::printf("  sole vs final foothold: L %.2f mm, R %.2f mm; mean |ZMP measured - ref| %.2f mm; COG estimate vs Bullet mean %.2f / max %.2f mm\n",
              1e3 * r.final_foot_error_m[0], 1e3 * r.final_foot_error_m[1], 1e3 * r.zmp_error_mean_m, 1e3 * r.cog_est_vs_true_mean_m,
              1e3 * r.cog_est_vs_true_max_m);
  if (r.joint_error_mean_rad.size() == 0) return;
  std::printf("  mean |encoder after SYNC - set-point| per joint [deg] (Table 7-4: 0.03-0.42):\n");
  for (int j = 0; j < r.joint_error_mean_rad.size(); ++j)
    std::printf("    %-20s %.3f\n", r.joint_names[static_cast<std::size_t>(j)].c_str(), r.joint_error_mean_rad[j] * 180.0 / M_PI);
  Eigen::Index worst = 0;
  r.joint_error_mean_rad.maxCoeff(&worst);
  std::printf("  worst joint %s %.3f deg, mean of all joints %.3f deg\n", r.joint_names[static_cast<std::size_t>(worst)].c_str(),
              r.joint_error_mean_rad[worst] * 180.0 / M_PI, r.joint_error_mean_rad.mean() * 180.0 / M_PI);
}

void expectWalked(const HilResult& r) {
  EXPECT_FALSE(r.fell) << r.fall_text;
  EXPECT_FALSE(r.safe_stopped) << r.alarm;
  EXPECT_FALSE(r.controller_failed) << r.controller_error;
  EXPECT_TRUE(r.finished);
}

bool haveRobot(const std::string& robot) {
  try {
    (void)robotUrdfPath(robot);
    return true;
  } catch (const std::exception&) {
    return false;
  }
}

// Table 7-4 through the CAN path: every joint's mean tracking error at most the dissertation's
// worst joint (0.42 deg), and the same walk as with the simulated motors.
// cog_limit_m: the encoder COG estimate (Fig. 7-13) against Bullet's true COG, horizontal.
void tableSevenFour(const std::string& scenario_name, double cog_limit_m) {
  const HilResult r = walkScenario(scenario_name, Motors::Can);
  ASSERT_TRUE(r.started) << "the drives did not come up";
  print(("can backend in the loop, " + scenario_name).c_str(), r);
  expectWalked(r);
  EXPECT_LT(r.final_foot_error_m[0], 0.05);
  EXPECT_LT(r.final_foot_error_m[1], 0.05);
  EXPECT_LT(r.cog_est_vs_true_max_m, cog_limit_m);
  for (int j = 0; j < r.joint_error_mean_rad.size(); ++j)
    EXPECT_LE(r.joint_error_mean_rad[j] * 180.0 / M_PI, 0.42) << r.joint_names[static_cast<std::size_t>(j)];
}

void sameFootholdsAsSimMotors(const std::string& scenario_name) {
  const HilResult sim = walkScenario(scenario_name, Motors::Sim);
  const HilResult can = walkScenario(scenario_name, Motors::Can);
  ASSERT_TRUE(can.started) << "the drives did not come up";
  print(("simulated motors, " + scenario_name).c_str(), sim);
  print(("can backend, " + scenario_name).c_str(), can);
  expectWalked(sim);
  expectWalked(can);
  // Step by step (the diagnosis of a difference): where each run's soles are at the step's end,
  // and how it got there.
  std::printf("  step | soles sim - CAN L / R [mm] | soles vs plan sim L / R, CAN L / R [mm] | ZMP err sim / CAN [mm] | ZMP vs desired sim / CAN [mm] | COG true-planned sim / CAN [mm] | "
              "ankle corr max sim / CAN [mrad] | dz max sim / CAN [mm] | leg joint err sim / CAN [deg]\n");
  for (std::size_t i = 0; i < std::min(sim.steps.size(), can.steps.size()); ++i) {
    const HilResult::Step &a = sim.steps[i], &b = can.steps[i];
    std::printf("  %4d | %6.2f / %6.2f | %5.2f / %5.2f, %5.2f / %5.2f | %6.1f / %6.1f | %6.1f / %6.1f | %6.1f / %6.1f | %5.1f / %5.1f | %4.2f / %4.2f | %5.3f / %5.3f\n", a.step,
                1e3 * (a.sole_W[0] - b.sole_W[0]).norm(), 1e3 * (a.sole_W[1] - b.sole_W[1]).norm(), 1e3 * a.sole_vs_plan_m[0], 1e3 * a.sole_vs_plan_m[1],
                1e3 * b.sole_vs_plan_m[0], 1e3 * b.sole_vs_plan_m[1], 1e3 * a.zmp_error_mean_m,
                1e3 * b.zmp_error_mean_m, 1e3 * a.zmp_measured_vs_desired_mean_m, 1e3 * b.zmp_measured_vs_desired_mean_m,
                1e3 * a.cog_true_vs_planned_mean_m, 1e3 * b.cog_true_vs_planned_mean_m, 1e3 * a.ankle_correction_max_rad,
                1e3 * b.ankle_correction_max_rad, 1e3 * a.foot_height_correction_max_m, 1e3 * b.foot_height_correction_max_m,
                a.leg_joint_error_mean_rad * 180.0 / M_PI, b.leg_joint_error_mean_rad * 180.0 / M_PI);
  }
  for (int s = 0; s < 2; ++s) {
    const double d = (sim.final_sole_W[s] - can.final_sole_W[s]).norm();
    std::printf("  %s sole: sim motors vs CAN motors %.2f mm apart\n", s == 0 ? "left" : "right", 1e3 * d);
    EXPECT_LE(d, 0.005) << (s == 0 ? "left" : "right") << " sole";
  }
}

TEST(CanWalk, SmallRobotTableSevenFourThroughTheCanBackend) { tableSevenFour("small_flat_10", 0.02); }

TEST(CanWalk, AdultRobotTableSevenFourThroughTheCanBackend) {
  if (!haveRobot("adult")) GTEST_SKIP() << "no adult robot model";
  // The adult's CAN walk completes with the drives' tracking within Table 7-4, but sways more than
  // with the simulated motors (docs/CAN.md "Tracking": mean |ZMP measured - ref| 65 mm against
  // 28 mm, the COG estimate up to 15 mm from Bullet's).
  tableSevenFour("adult_flat_10", 0.05);
}

TEST(CanWalk, SmallRobotFootholdsWithCanMotorsWithin5mmOfSimMotors) { sameFootholdsAsSimMotors("small_flat_10"); }


}  // namespace
}  // namespace walk::can
