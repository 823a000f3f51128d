// Every Jacobian of chapter 3 against central finite differences of what it differentiates:
// frame pose (3-5..3-8), the chain rotation J_stance (3-9), the COG (3-13..3-18) and the
// momentum (3-20..3-37), at random postures, in the floating-base form and in the F-form with
// either foot as stance. Tolerance: max |J - J_fd| <= 1e-6 max |J_fd| (see kinematics_fd.hpp).
#include <gtest/gtest.h>

#include <sstream>

#include "kinematics_fd.hpp"
#include "robots.hpp"
#include "test_models.hpp"
#include "walk/kinematics/cog_jacobian.hpp"
#include "walk/kinematics/frame_jacobian.hpp"
#include "walk/kinematics/momentum_jacobian.hpp"

using namespace walk;
using walk::test::kFdRelTol;
using walk::test::Posture;
using walk::test::relativeError;

namespace {

std::string rootName(const JacobianRoot& root) {
  if (!root.isFixedFoot()) return "floating base";
  return std::string("F-form, stance ") + sideName(root.stance);
}

// Largest relative error seen per Jacobian kind, with where it happened.
struct Worst {
  double error = 0.0;
  std::string where;
  void update(double e, const std::string& w) {
    if (e > error) {
      error = e;
      where = w;
    }
  }
};

struct Report {
  Worst frame, chain, cog, momentum;
  int checks = 0;
};

void checkPosture(Posture& s, Report& r, const std::string& tag) {
  const Model& m = s.model();
  const JacobianRoot& root = s.root();
  const int nv = s.nv();
  Eigen::MatrixXd J6(6, nv), J3(3, nv), J_P(3, nv), J_L(3, nv);
  // Frames: pose (position rows, then orientation rows) and the chain rotation relative to the root.
  for (int f = 0; f < static_cast<int>(m.frames.size()); ++f) {
    frameJacobian(m, s.kin, f, root, J6);
    Eigen::MatrixXd fd(6, nv);
    fd.topRows<3>() = s.fdJacobian([f](const KinematicsData& k) -> Eigen::VectorXd { return k.X_WF[f].p; });
    fd.bottomRows<3>() = s.fdRotationJacobian([f](const KinematicsData& k) { return k.X_WF[f].R; });
    r.frame.update(relativeError(J6, fd), tag + ", frame '" + m.frames[f].name + "'");
    const int b = m.frames[f].body;
    chainOrientationJacobian(m, s.kin, b, root, J3);
    const Eigen::MatrixXd fd_chain =
        fd.bottomRows<3>() - s.fdRotationJacobian([](const KinematicsData& k) { return k.X_WB[0].R; });
    r.chain.update(relativeError(J3, fd_chain), tag + ", chain to '" + m.bodies[b].name + "'");
    r.checks += 2;
  }
  // COG (3-12) and its Jacobian.
  cogJacobian(m, s.kin, root, J3);
  r.cog.update(relativeError(J3, s.fdJacobian([](const KinematicsData& k) -> Eigen::VectorXd { return k.p_WCog; })),
               tag);
  // Momentum Jacobians against the link-by-link momentum of finite-difference link velocities.
  MomentumData md(m);
  momentumJacobians(m, s.kin, root, md, J_P, J_L);
  Eigen::MatrixXd J_h(6, nv);
  J_h << J_P, J_L;
  r.momentum.update(relativeError(J_h, s.fdMomentumJacobian()), tag);
  r.checks += 2;
}

void expectReport(const Report& r, const std::string& model_name) {
  EXPECT_LE(r.frame.error, kFdRelTol) << model_name << ": frame Jacobian, worst at " << r.frame.where;
  EXPECT_LE(r.chain.error, kFdRelTol) << model_name << ": chain orientation Jacobian, worst at " << r.chain.where;
  EXPECT_LE(r.cog.error, kFdRelTol) << model_name << ": COG Jacobian, worst at " << r.cog.where;
  EXPECT_LE(r.momentum.error, kFdRelTol) << model_name << ": momentum Jacobians, worst at " << r.momentum.where;
  std::cout << "[ worst rel. err ] " << model_name << ": frame " << r.frame.error << ", chain " << r.chain.error
            << ", COG " << r.cog.error << ", momentum " << r.momentum.error << " (" << r.checks
            << " checks; worst frame: " << r.frame.where << ")\n";
}

// 100 random postures x {floating base, F-form left stance, F-form right stance}.
void checkRobot(const Model& m, std::uint32_t seed0) {
  ASSERT_TRUE(m.hasLegs());
  Report r;
  for (int k = 0; k < 100; ++k) {
    const std::uint32_t seed = seed0 + static_cast<std::uint32_t>(k);
    const Eigen::VectorXd q = test::randomPosture(m, seed);
    for (const JacobianRoot root :
         {JacobianRoot::floatingBase(), JacobianRoot::fixedFoot(Side::Left), JacobianRoot::fixedFoot(Side::Right)}) {
      Posture s(m, root, q, test::randomPose(seed * 7 + 3));
      checkPosture(s, r, "posture " + std::to_string(k) + ", " + rootName(root));
    }
  }
  expectReport(r, m.name);
}

}  // namespace

TEST(JacobiansVsFiniteDifferences, TestBiped) { checkRobot(test::makeTestBiped(), 1000); }

TEST(JacobiansVsFiniteDifferences, SmallRobot) { checkRobot(test::smallRobot(), 2000); }

TEST(JacobiansVsFiniteDifferences, AdultRobot) { checkRobot(test::adultRobot(), 3000); }

// Trees with general (non-principal) axes and rotated joint frames: floating-base form only
// (they have no legs, so no F-form).
TEST(JacobiansVsFiniteDifferences, RandomTreesFloatingBase) {
  Report r;
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const Model m = test::makeRandomTree(seed, 4 + static_cast<int>(seed % 17));
    for (int k = 0; k < 5; ++k) {
      Posture s(m, JacobianRoot::floatingBase(), test::randomPosture(m, seed * 100 + k), test::randomPose(seed + 77 * k));
      checkPosture(s, r, m.name + ", posture " + std::to_string(k));
    }
  }
  expectReport(r, "random trees");
}
