#include <gtest/gtest.h>

#include "robots.hpp"
#include "walk/ik/initial_posture.hpp"
#include "walk/kinematics/forward_kinematics.hpp"

namespace walk::ik {
namespace {

void expectCrouched(const Model& model, double drop_m) {
  const InitialPosture p = solveCrouchedPosture(model, drop_m);
  ASSERT_TRUE(p.result.success()) << p.result.message;
  KinematicsData kin(model);
  forwardKinematicsFixedFoot(model, p.q, Side::Left, p.X_WSole[0], kin);
  const Pose X_WR = kin.X_WF[model.legs[1].sole_frame];
  EXPECT_LT((X_WR.p - p.X_WSole[1].p).norm(), 2e-4);
  EXPECT_LT((kin.p_WCog - p.p_WCog).norm(), 2e-4);
  EXPECT_NEAR(kin.p_WCog.z(), p.zero_posture_cog_height_m - drop_m, 2e-4);
  EXPECT_TRUE(kin.X_WB[0].R.isApprox(Eigen::Matrix3d::Identity(), 1e-3));
  // Knees bent, clear of their lower limit.
  for (const Leg& leg : model.legs) EXPECT_GT(p.q(Model::qIndex(leg.body[3])), 0.1);
  std::printf("%s: %d iterations, COG height %.4f m (zero posture %.4f m), knee %.3f rad\n", model.name.c_str(),
              p.result.iterations, kin.p_WCog.z(), p.zero_posture_cog_height_m, p.q(Model::qIndex(model.legs[0].body[3])));
}

TEST(InitialPosture, SmallRobotCrouches) { expectCrouched(walk::test::smallRobot(), 0.02); }
TEST(InitialPosture, AdultRobotCrouches) { expectCrouched(walk::test::adultRobot(), 0.06); }

}  // namespace
}  // namespace walk::ik
