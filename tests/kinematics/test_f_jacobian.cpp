// The Fixed-Leg-Motion form (3-6..3-8, 3-18, 3-23, 3-36) is the floating-base form with the
// stance-sole constraint eliminated: J_F = J_q + J_root T, where T = -A^-1 B maps the joint
// velocities to the root twist that keeps the sole still (A, B: root and joint columns of the
// sole's floating-base Jacobian). An algebraic check independent of finite differences.
#include <gtest/gtest.h>

#include <Eigen/LU>

#include "kinematics_fd.hpp"
#include "robots.hpp"
#include "test_models.hpp"
#include "walk/kinematics/cog_jacobian.hpp"
#include "walk/kinematics/frame_jacobian.hpp"
#include "walk/kinematics/global_jacobian.hpp"
#include "walk/kinematics/momentum_jacobian.hpp"

using namespace walk;

namespace {

Eigen::MatrixXd eliminate(const Eigen::MatrixXd& J_float, const Eigen::MatrixXd& T) {
  const int nq = static_cast<int>(T.cols());
  return J_float.rightCols(nq) + J_float.leftCols<6>() * T;
}

void expectFFormIsConstrainedFloatingForm(const Model& m) {
  KinematicsData kin(m);
  MomentumData md(m);
  const int nq = m.nq();
  const JacobianRoot fb = JacobianRoot::floatingBase();
  double worst = 0.0;
  for (int k = 0; k < 20; ++k) {
    forwardKinematics(m, test::randomPosture(m, 60 + k), test::randomPose(61 + k), kin);
    for (Side s : {Side::Left, Side::Right}) {
      const JacobianRoot ff = JacobianRoot::fixedFoot(s);
      Eigen::MatrixXd J_sole(6, nq + 6);
      frameJacobian(m, kin, m.legs[index(s)].sole_frame, fb, J_sole);
      const Eigen::Matrix<double, 6, 6> A = J_sole.leftCols<6>();
      const Eigen::MatrixXd T = -(A.inverse() * J_sole.rightCols(nq));
      Eigen::MatrixXd Jf(6, nq + 6), JF(6, nq);
      for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
        frameJacobian(m, kin, f, fb, Jf);
        frameJacobian(m, kin, f, ff, JF);
        worst = std::max(worst, test::relativeError(JF, eliminate(Jf, T)));
      }
      Eigen::MatrixXd Cf(3, nq + 6), CF(3, nq);
      cogJacobian(m, kin, fb, Cf);
      cogJacobian(m, kin, ff, CF);
      worst = std::max(worst, test::relativeError(CF, eliminate(Cf, T)));
      Eigen::MatrixXd Pf(3, nq + 6), Lf(3, nq + 6), PF(3, nq), LF(3, nq);
      momentumJacobians(m, kin, fb, md, Pf, Lf);
      momentumJacobians(m, kin, ff, md, PF, LF);
      worst = std::max(worst, test::relativeError(PF, eliminate(Pf, T)));
      worst = std::max(worst, test::relativeError(LF, eliminate(Lf, T)));
    }
  }
  EXPECT_LT(worst, 1e-12) << m.name;
}

}  // namespace

TEST(FJacobian, IsTheFloatingFormWithTheStanceSoleHeld) {
  expectFFormIsConstrainedFloatingForm(test::makeTestBiped());
  expectFFormIsConstrainedFloatingForm(test::smallRobot());
  expectFFormIsConstrainedFloatingForm(test::adultRobot());
}

TEST(FJacobian, StanceSoleAndStanceLegBelowTheJointDoNotMove) {
  const Model& m = test::smallRobot();
  KinematicsData kin(m);
  for (Side s : {Side::Left, Side::Right}) {
    forwardKinematicsFixedFoot(m, test::randomPosture(m, 7), s, test::randomPose(8), kin);
    Eigen::MatrixXd J(6, m.nq());
    frameJacobian(m, kin, m.legs[index(s)].sole_frame, JacobianRoot::fixedFoot(s), J);
    EXPECT_EQ(test::maxAbsDiff(J, Eigen::MatrixXd::Zero(6, m.nq())), 0.0) << sideName(s);
    // The swing sole, seen with the other stance, does move with the (then) stance joints.
    frameJacobian(m, kin, m.legs[index(s)].sole_frame, JacobianRoot::fixedFoot(otherSide(s)), J);
    const int hip_yaw = m.legs[index(otherSide(s))].body[0];
    EXPECT_GT(J.col(hip_yaw - 1).norm(), 0.0) << sideName(s);
  }
}

TEST(FJacobian, LeglessModelIsRejectedByName) {
  const Model tree = test::makeRandomTree(3, 6);
  KinematicsData kin(tree);
  forwardKinematics(tree, Eigen::VectorXd::Zero(tree.nq()), Pose{}, kin);
  Eigen::MatrixXd J(3, tree.nq());
  try {
    cogJacobian(tree, kin, JacobianRoot::fixedFoot(Side::Left), J);
    FAIL() << "accepted the F-form without legs";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(tree.name), std::string::npos) << e.what();
  }
}
