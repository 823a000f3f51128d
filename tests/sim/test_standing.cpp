// Both robots standing on flat ground in a crouched posture, the servos holding it (targets = the
// initial posture) for 3 s: no fall, no drift, the ground carries the weight, and the ZMP measured
// by the ankle F/T sensors is inside the support polygon, under the COG.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"
#include "sim_test_helpers.hpp"

namespace walk::sim {
namespace {

struct StandCase {
  std::string robot;
  double zmp_tolerance_m;
};

void PrintTo(const StandCase& c, std::ostream* os) { *os << c.robot; }

class Standing : public ::testing::TestWithParam<StandCase> {};

TEST_P(Standing, HoldsPostureForThreeSeconds) {
  const StandCase& c = GetParam();
  const Model& model = test::robot(c.robot);
  test::StandingRig rig(model);
  const Pose X0 = rig.world.pelvisPose();
  rig.run(3.0);
  ASSERT_FALSE(rig.fall->fallen()) << c.robot << ": " << reasonName(rig.fall->report()->reason) << " "
                                   << rig.fall->report()->link;
  EXPECT_LT((rig.world.pelvisPose().p - X0.p).norm(), 0.01) << c.robot;

  // The ground carries the weight (both feet, forces from the contact manifolds).
  const double weight_N = model.total_mass_kg * 9.81;
  const Eigen::Vector3d f = rig.world.totalRobotContactForce_W();
  EXPECT_NEAR(f.z(), weight_N, 0.02 * weight_N) << c.robot;
  EXPECT_LT(f.head<2>().norm(), 0.02 * weight_N) << c.robot;
  const SensorReadings& r = rig.sensors->readings();
  EXPECT_NEAR(r.cop[0].normal_force_N + r.cop[1].normal_force_N, weight_N, 0.02 * weight_N);
  EXPECT_TRUE(r.in_contact[0] && r.in_contact[1]);

  // Measured ZMP: inside the support polygon (the two parallel foot rectangles and the gap
  // between them) and under the COG.
  ASSERT_TRUE(r.zmp.valid);
  const RobotShapes& shapes = rig.world.robotShapes();
  for (int s = 0; s < 2; ++s) {
    const Pose X_WS = rig.world.bodyPose(model.legs[s].foot_body) * model.frames[model.legs[s].sole_frame].X_BF;
    const Eigen::Vector3d p_S = X_WS.inverse() * r.zmp.p_W;
    const Eigen::Vector3d& center = shapes.foot_center_S[s];
    const Eigen::Vector3d& half = shapes.foot_half_extents_m[s];
    EXPECT_LT(std::abs(p_S.x() - center.x()), half.x()) << c.robot << " ZMP outside the feet along x";
    EXPECT_NEAR(p_S.z(), 0.0, 1e-3);  // the soles sink into the ground by micrometres
  }
  const Eigen::Vector3d p_L = rig.world.bodyPose(model.legs[0].foot_body).p;
  const Eigen::Vector3d p_R = rig.world.bodyPose(model.legs[1].foot_body).p;
  EXPECT_LT(r.zmp.p_W.y(), p_L.y());
  EXPECT_GT(r.zmp.p_W.y(), p_R.y());
  const Eigen::Vector3d cog = rig.world.cog_W();
  EXPECT_LT((r.zmp.p_W - cog).head<2>().norm(), c.zmp_tolerance_m) << c.robot << " ZMP " << r.zmp.p_W.transpose()
                                                                      << ", COG " << cog.transpose();

  // The IMU at rest reads +g upward (specific force) and no rotation.
  const Eigen::Vector3d f_W = r.R_WImu * r.specific_force_Imu;
  EXPECT_NEAR(f_W.z(), 9.81, 0.05) << c.robot;
  EXPECT_LT(f_W.head<2>().norm(), 0.05) << c.robot;
  EXPECT_LT(r.omega_Imu.norm(), 0.01) << c.robot;

  // The servo holds the posture: joint errors stay small.
  rig.motors.read(rig.state);
  EXPECT_LT((rig.state.q - rig.q0).cwiseAbs().maxCoeff(), 0.05) << c.robot;
}

INSTANTIATE_TEST_SUITE_P(Robots, Standing, ::testing::Values(StandCase{"small", 0.01}, StandCase{"adult", 0.02}),
                         [](const auto& info) { return info.param.robot; });

TEST(Standing, ControlCyclesDoNotAllocateAfterWarmUp) {
  test::StandingRig rig(test::robot("small"));
  rig.run(0.2);  // Bullet's internal arrays reach their size with the contact set
  const long n = walk::test::allocationsDuring([&] {
    for (int i = 0; i < 100; ++i) {
      rig.motors.read(rig.state);
      rig.motors.write(rig.command);
      rig.runner->runCycle();
    }
  });
  EXPECT_EQ(n, 0);
}

}  // namespace
}  // namespace walk::sim
