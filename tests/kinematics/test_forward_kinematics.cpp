// Forward kinematics (principal-axis fast path, fixed-foot form), COG (3-12) and the accumulated
// mass and first moment (3-21, 3-27) against plain reference computations.
#include <gtest/gtest.h>

#include <functional>

#include "kinematics_fd.hpp"
#include "robots.hpp"
#include "test_models.hpp"
#include "walk/kinematics/forward_kinematics.hpp"

using namespace walk;

namespace {

// Reference FK: X_WB = X_WP * X_PJ * Rot(axis, q) with Eigen's AngleAxis, no shortcuts.
std::vector<Pose> referenceFk(const Model& m, const Eigen::VectorXd& q, const Pose& X_WR) {
  std::vector<Pose> X(m.bodies.size());
  X[0] = X_WR;
  for (size_t b = 1; b < m.bodies.size(); ++b) {
    Pose X_JB;
    X_JB.R = Eigen::AngleAxisd(q[b - 1], m.bodies[b].axis_B).toRotationMatrix();
    X[b] = X[m.bodies[b].parent] * m.bodies[b].X_PJ * X_JB;
  }
  return X;
}

// The test biped with negative principal axes and rotated joint origins, to cover every
// branch of the fast path.
Model bipedWithMixedAxes() {
  Model m = test::makeTestBiped();
  for (size_t b = 1; b < m.bodies.size(); ++b) {
    if (b % 3 == 0) m.bodies[b].axis_B = -m.bodies[b].axis_B;
    if (b % 4 == 1) m.bodies[b].X_PJ.R = rpy(0.1 * b, -0.05 * b, 0.2);
  }
  m.finalize();
  return m;
}

void expectFkMatchesReference(const Model& m, int postures) {
  KinematicsData d(m);
  double worst = 0.0;
  for (int k = 0; k < postures; ++k) {
    const Eigen::VectorXd q = test::randomPosture(m, 500 + k);
    const Pose X_WR = test::randomPose(900 + k);
    forwardKinematics(m, q, X_WR, d);
    const std::vector<Pose> ref = referenceFk(m, q, X_WR);
    Eigen::Vector3d h = Eigen::Vector3d::Zero();
    for (size_t b = 0; b < m.bodies.size(); ++b) {
      worst = std::max({worst, (d.X_WB[b].R - ref[b].R).cwiseAbs().maxCoeff(),
                        (d.X_WB[b].p - ref[b].p).cwiseAbs().maxCoeff()});
      if (b > 0) {
        const Eigen::Vector3d z_ref = ref[m.bodies[b].parent].R * m.bodies[b].X_PJ.R * m.bodies[b].axis_B;
        worst = std::max(worst, (d.z_W[b] - z_ref).cwiseAbs().maxCoeff());
      }
      h += m.bodies[b].mass_kg * (ref[b] * m.bodies[b].p_BCom);
    }
    worst = std::max(worst, (d.p_WCog - h / m.total_mass_kg).cwiseAbs().maxCoeff());
    for (size_t f = 0; f < m.frames.size(); ++f) {
      const Pose X = ref[m.frames[f].body] * m.frames[f].X_BF;
      worst = std::max({worst, (d.X_WF[f].R - X.R).cwiseAbs().maxCoeff(), (d.X_WF[f].p - X.p).cwiseAbs().maxCoeff()});
    }
  }
  EXPECT_LT(worst, 1e-12) << m.name;
}

}  // namespace

TEST(ForwardKinematics, MatchesReferenceOnAllModels) {
  expectFkMatchesReference(test::makeTestBiped(), 50);
  expectFkMatchesReference(bipedWithMixedAxes(), 50);
  for (std::uint32_t seed = 1; seed <= 10; ++seed) expectFkMatchesReference(test::makeRandomTree(seed, 12), 5);
  expectFkMatchesReference(test::smallRobot(), 50);
  expectFkMatchesReference(test::adultRobot(), 50);
}

TEST(ForwardKinematics, AccumulatedMassAndFirstMomentAreSubtreeSums) {
  for (const Model* m : {&test::smallRobot(), &test::adultRobot()}) {
    KinematicsData d(*m);
    forwardKinematics(*m, test::randomPosture(*m, 3), test::randomPose(4), d);
    EXPECT_NEAR(d.accumulated_mass_kg[0], m->total_mass_kg, 1e-12 * m->total_mass_kg);
    for (int b = 0; b < static_cast<int>(m->bodies.size()); ++b) {
      double mass = 0.0;
      Eigen::Vector3d h = Eigen::Vector3d::Zero();
      for (int k = b; k < m->subtree_end[b]; ++k) {
        mass += m->bodies[k].mass_kg;
        h += m->bodies[k].mass_kg * d.p_WBcom[k];
      }
      EXPECT_NEAR(d.accumulated_mass_kg[b], mass, 1e-12) << m->bodies[b].name;
      EXPECT_LT((d.accumulated_first_moment_W[b] - h).norm(), 1e-12 * (1.0 + h.norm())) << m->bodies[b].name;
    }
  }
}

TEST(ForwardKinematics, FixedFootHoldsEitherSoleAndAgreesWithTheFloatingForm) {
  for (const Model* m : {&test::smallRobot(), &test::adultRobot()}) {
    KinematicsData d(*m), d2(*m);
    for (Side s : {Side::Left, Side::Right}) {
      const Pose X_WS = test::randomPose(11 + index(s));
      const Eigen::VectorXd q = test::randomPosture(*m, 12 + index(s));
      forwardKinematicsFixedFoot(*m, q, s, X_WS, d);
      const Pose& X = d.X_WF[m->legs[index(s)].sole_frame];
      EXPECT_LT((X.R - X_WS.R).cwiseAbs().maxCoeff(), 1e-12) << m->name << " " << sideName(s);
      EXPECT_LT((X.p - X_WS.p).cwiseAbs().maxCoeff(), 1e-12) << m->name << " " << sideName(s);
      // The same posture from the root pose it implies.
      forwardKinematics(*m, q, d.X_WB[0], d2);
      for (size_t b = 0; b < m->bodies.size(); ++b)
        EXPECT_LT((d.X_WB[b].p - d2.X_WB[b].p).cwiseAbs().maxCoeff(), 1e-12) << m->bodies[b].name;
    }
  }
}

TEST(ForwardKinematics, RejectsMismatchedInputNamingSizes) {
  const Model m = test::makeTestBiped();
  KinematicsData d(m);
  try {
    forwardKinematics(m, Eigen::VectorXd::Zero(m.nq() + 1), Pose{}, d);
    FAIL() << "accepted a q of the wrong size";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("19"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("18"), std::string::npos) << e.what();
  }
  const Model tree = test::makeRandomTree(1, 5);
  EXPECT_THROW(forwardKinematics(tree, Eigen::VectorXd::Zero(tree.nq()), Pose{}, d), std::invalid_argument);
  KinematicsData dt(tree);
  EXPECT_THROW(forwardKinematicsFixedFoot(tree, Eigen::VectorXd::Zero(tree.nq()), Side::Left, Pose{}, dt),
               std::invalid_argument);
}
