// The Bullet multibodies built from a walk::Model: same masses, limits and kinematics.
#include <gtest/gtest.h>

#include "dynamics_test_util.hpp"
#include "walk/kinematics/forward_kinematics.hpp"

namespace walk {
namespace {

double totalMass(const btMultiBody& m) {
  double M = m.getBaseMass();
  for (int i = 0; i < m.getNumLinks(); ++i) M += m.getLinkMass(i);
  return M;
}

void expectPosesMatch(const Model& model, const sim::MultiBodyModel& mb, const KinematicsData& kin,
                      const std::string& what) {
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const Pose X = sim::bodyPose(mb, static_cast<int>(b));
    EXPECT_LT((X.p - kin.X_WB[b].p).norm(), 1e-12) << what << ", body " << model.bodies[b].name;
    EXPECT_LT((X.R - kin.X_WB[b].R).norm(), 1e-12) << what << ", body " << model.bodies[b].name;
  }
}

TEST(MultiBodyBuilder, FloatingAndFixedFootHaveTheModelMassAndLimits) {
  for (const auto& [name, model] : test::dynamicsRobots()) {
    const sim::MultiBodyModel floating = sim::buildFloatingBaseMultiBody(model);
    EXPECT_NEAR(totalMass(*floating.multibody), model.total_mass_kg, 1e-12) << name;
    EXPECT_FALSE(floating.multibody->hasFixedBase());
    EXPECT_EQ(floating.multibody->getNumDofs(), model.nq());
    for (Side s : {Side::Left, Side::Right}) {
      const sim::MultiBodyModel fixed = sim::buildFixedFootMultiBody(model, s);
      EXPECT_NEAR(totalMass(*fixed.multibody), model.total_mass_kg, 1e-12) << name << " " << sideName(s);
      EXPECT_TRUE(fixed.multibody->hasFixedBase());
      EXPECT_EQ(fixed.tree.body[0], model.legs[index(s)].foot_body);
      EXPECT_EQ(fixed.multibody->getNumDofs(), model.nq());
    }
    for (int link = 0; link < floating.numLinks(); ++link) {
      const Body& joint = model.bodies[floating.q_index_of_link[link] + 1];
      const btMultibodyLink& l = floating.multibody->getLink(link);
      EXPECT_EQ(l.m_jointLowerLimit, joint.limits.q_min_rad);
      EXPECT_EQ(l.m_jointUpperLimit, joint.limits.q_max_rad);
      EXPECT_EQ(l.m_jointMaxForce, joint.limits.effort_max_Nm);
      EXPECT_EQ(std::string(l.m_jointName), joint.joint_name);
    }
  }
}

TEST(MultiBodyBuilder, PrincipalAxesDiagonaliseTheInertia) {
  std::mt19937 rng(13);
  const Model model = test::withRotatedInertias(test::makeRandomTree(3, 12), rng);
  const sim::MultiBodyModel mb = sim::buildFloatingBaseMultiBody(model);
  for (size_t b = 0; b < model.bodies.size(); ++b) {
    const Eigen::Matrix3d& R = mb.X_BL[b].R;
    const Eigen::Matrix3d I_L = R.transpose() * model.bodies[b].I_Com_B * R;
    const int link = mb.link_of_body[b];
    const Eigen::Vector3d moments =
        sim::fromBullet(link < 0 ? mb.multibody->getBaseInertia() : mb.multibody->getLinkInertia(link));
    EXPECT_LT((I_L - Eigen::Matrix3d(moments.asDiagonal())).norm(), 1e-12 * I_L.norm()) << "body " << b;
    EXPECT_NEAR(R.determinant(), 1.0, 1e-12);
  }
}

TEST(MultiBodyBuilder, FloatingBasePosesMatchForwardKinematics) {
  std::mt19937 rng(11);
  std::vector<test::NamedModel> models = test::dynamicsRobots();
  models.push_back({"random_tree", test::withRotatedInertias(test::makeRandomTree(5, 20), rng)});
  for (auto& [name, model] : models) {
    sim::MultiBodyModel mb = sim::buildFloatingBaseMultiBody(model);
    KinematicsData kin(model);
    for (int trial = 0; trial < 5; ++trial) {
      const Eigen::VectorXd q = test::randomPosture(model, 100 + trial);
      const Pose X_WR = test::randomPose(rng);
      forwardKinematics(model, q, X_WR, kin);
      sim::setBasePose(mb, X_WR);
      sim::setJointState(mb, q, Eigen::VectorXd::Zero(model.nq()));
      expectPosesMatch(model, mb, kin, name + " floating");
    }
  }
}

TEST(MultiBodyBuilder, FixedFootPosesMatchFixedFootKinematics) {
  std::mt19937 rng(12);
  for (auto& [name, model] : test::dynamicsRobots()) {
    KinematicsData kin(model);
    for (Side s : {Side::Left, Side::Right}) {
      sim::MultiBodyModel mb = sim::buildFixedFootMultiBody(model, s);
      for (int trial = 0; trial < 5; ++trial) {
        const Eigen::VectorXd q = test::randomPosture(model, 200 + trial);
        forwardKinematicsFixedFoot(model, q, s, test::randomPose(rng), kin);
        sim::setBasePose(mb, kin.X_WB[mb.tree.base_body]);
        sim::setJointState(mb, q, Eigen::VectorXd::Zero(model.nq()));
        expectPosesMatch(model, mb, kin, name + " fixed " + sideName(s) + " foot");
      }
    }
  }
}

TEST(MultiBodyBuilder, RejectsBadInput) {
  const Model tree = test::makeRandomTree(1, 5);
  EXPECT_THROW(sim::buildFixedFootMultiBody(tree, Side::Left), std::invalid_argument);
  sim::MultiBodyModel mb = sim::buildFixedRootMultiBody(tree);
  EXPECT_THROW(sim::setJointState(mb, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(4)), std::invalid_argument);
}

}  // namespace
}  // namespace walk
