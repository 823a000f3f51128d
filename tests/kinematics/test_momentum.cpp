// Momentum summed link by link (2-29..2-34) against the Jacobian form (3-37), and the body
// twists of the F-form (the held sole does not move).
#include <gtest/gtest.h>

#include <random>

#include "kinematics_fd.hpp"
#include "robots.hpp"
#include "test_models.hpp"
#include "walk/kinematics/body_velocity.hpp"
#include "walk/kinematics/frame_jacobian.hpp"
#include "walk/kinematics/momentum.hpp"
#include "walk/kinematics/momentum_jacobian.hpp"

using namespace walk;

namespace {

Eigen::VectorXd randomVelocity(int nv, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  Eigen::VectorXd v(nv);
  for (int i = 0; i < nv; ++i) v[i] = u(rng);
  return v;
}

double relative(const Eigen::MatrixXd& a, const Eigen::MatrixXd& ref) { return test::relativeError(a, ref); }

void expectLinkMomentumEqualsJacobianForm(const Model& m, std::uint32_t seed0) {
  KinematicsData kin(m);
  MomentumData md(m);
  BodyVelocityData vel(m);
  double worst = 0.0, worst_about_sole = 0.0;
  for (int k = 0; k < 100; ++k) {
    const std::uint32_t seed = seed0 + static_cast<std::uint32_t>(k);
    const Eigen::VectorXd q = test::randomPosture(m, seed);
    for (const JacobianRoot root :
         {JacobianRoot::floatingBase(), JacobianRoot::fixedFoot(Side::Left), JacobianRoot::fixedFoot(Side::Right)}) {
      if (root.isFixedFoot())
        forwardKinematicsFixedFoot(m, q, root.stance, test::randomPose(seed + 5), kin);
      else
        forwardKinematics(m, q, test::randomPose(seed + 5), kin);
      const int nv = root.nv(m);
      const Eigen::VectorXd v = randomVelocity(nv, seed * 3 + 1);
      const Momentum h = linkMomentum(m, kin, root, v, vel);
      Eigen::MatrixXd J_P(3, nv), J_L(3, nv);
      momentumJacobians(m, kin, root, md, J_P, J_L);
      const Eigen::Vector3d P_jac = J_P * v, L_jac = J_L * v;
      worst = std::max({worst, relative(P_jac, h.P_W), relative(L_jac, h.L_WG)});
      // About the support point (stance sole origin), as (2-34) and (3-34) take it.
      const Eigen::Vector3d p_S = kin.X_WF[m.legs[index(root.stance)].sole_frame].p;
      shiftAngularMomentumJacobian(kin.p_WCog, p_S, J_P, J_L);
      worst_about_sole = std::max(worst_about_sole, relative(J_L * v, angularMomentumAbout(h, kin.p_WCog, p_S)));
    }
  }
  EXPECT_LE(worst, 1e-9) << m.name;
  EXPECT_LE(worst_about_sole, 1e-9) << m.name;
  std::cout << "[ worst rel. err ] " << m.name << ": link momentum vs (3-37) " << worst << ", about the sole "
            << worst_about_sole << "\n";
}

}  // namespace

TEST(Momentum, LinkByLinkEqualsJacobianFormTestBiped) { expectLinkMomentumEqualsJacobianForm(test::makeTestBiped(), 10); }
TEST(Momentum, LinkByLinkEqualsJacobianFormSmallRobot) { expectLinkMomentumEqualsJacobianForm(test::smallRobot(), 20); }
TEST(Momentum, LinkByLinkEqualsJacobianFormAdultRobot) { expectLinkMomentumEqualsJacobianForm(test::adultRobot(), 30); }

TEST(Momentum, FixedFootTwistsHoldTheSoleAndMatchFrameJacobians) {
  const Model& m = test::smallRobot();
  KinematicsData kin(m);
  BodyVelocityData vel(m);
  for (Side s : {Side::Left, Side::Right}) {
    const JacobianRoot root = JacobianRoot::fixedFoot(s);
    forwardKinematicsFixedFoot(m, test::randomPosture(m, 41), s, test::randomPose(42), kin);
    const Eigen::VectorXd v = randomVelocity(m.nq(), 43);
    bodyVelocities(m, kin, root, v, vel);
    const Leg& leg = m.legs[index(s)];
    const Eigen::Vector3d p_S = kin.X_WF[leg.sole_frame].p;
    const Eigen::Vector3d v_sole = vel.v_WB[leg.foot_body] + vel.w_WB[leg.foot_body].cross(p_S - kin.X_WB[leg.foot_body].p);
    EXPECT_LT(vel.w_WB[leg.foot_body].norm(), 1e-12) << sideName(s);
    EXPECT_LT(v_sole.norm(), 1e-12) << sideName(s);
    // Every frame's twist equals its F-Jacobian times v.
    Eigen::MatrixXd J(6, m.nq());
    for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
      frameJacobian(m, kin, f, root, J);
      const int b = m.frames[f].body;
      const Eigen::Vector3d v_F = vel.v_WB[b] + vel.w_WB[b].cross(kin.X_WF[f].p - kin.X_WB[b].p);
      const Eigen::VectorXd Jv = J * v;
      EXPECT_LT(test::maxAbsDiff(Jv.head(3), v_F), 1e-12) << m.frames[f].name;
      EXPECT_LT(test::maxAbsDiff(Jv.tail(3), vel.w_WB[b]), 1e-12) << m.frames[f].name;
    }
  }
}

TEST(Momentum, RejectsAVelocityOfTheWrongSize) {
  const Model m = test::makeTestBiped();
  KinematicsData kin(m);
  BodyVelocityData vel(m);
  forwardKinematics(m, Eigen::VectorXd::Zero(m.nq()), Pose{}, kin);
  try {
    linkMomentum(m, kin, JacobianRoot::floatingBase(), Eigen::VectorXd::Zero(m.nq()), vel);
    FAIL() << "accepted nq entries for the floating-base form";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("expected 24"), std::string::npos) << e.what();
  }
  Eigen::MatrixXd J_P(3, m.nq()), J_L(3, m.nq() + 6);
  MomentumData md(m);
  EXPECT_THROW(momentumJacobians(m, kin, JacobianRoot::fixedFoot(Side::Left), md, J_P, J_L), std::invalid_argument);
}
