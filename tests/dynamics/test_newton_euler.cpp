// Newton-Euler inverse dynamics (2-19..2-28) checked against Bullet's forward dynamics
// (Featherstone's articulated-body algorithm) and against statics.
#include <gtest/gtest.h>

#include <cstdio>

#include "dynamics_test_util.hpp"
#include "walk/dynamics/newton_euler.hpp"
#include "walk/kinematics/cog_jacobian.hpp"
#include "walk/kinematics/forward_kinematics.hpp"

namespace walk {
namespace {

constexpr double kRelTol = 1e-6;  // the acceptance bound of the issue

// Commanded accelerations -> NE torques -> Bullet (stance foot fixed, no contact) -> accelerations.
TEST(NewtonEuler, FixedFootTorquesReproduceCommandedAccelerationsInBullet) {
  std::mt19937 rng(1);
  for (auto& [name, model] : test::dynamicsRobots()) {
    KinematicsData kin(model);
    NewtonEulerData ne(model);
    for (Side s : {Side::Left, Side::Right}) {
      sim::MultiBodyModel mb = sim::buildFixedFootMultiBody(model, s);
      double worst = 0.0;
      for (int trial = 0; trial < 10; ++trial) {
        const Eigen::VectorXd q = test::randomPosture(model, 300 + trial);
        const Eigen::VectorXd q_dot = test::randomVector(rng, model.nq(), 2.0);
        const Eigen::VectorXd q_ddot = test::randomVector(rng, model.nq(), 10.0);
        forwardKinematicsFixedFoot(model, q, s, test::randomPose(rng), kin);
        newtonEulerFixedFoot(model, kin, q_dot, q_ddot, s, ne);

        sim::setBasePose(mb, kin.X_WB[mb.tree.base_body]);
        sim::setJointState(mb, q, q_dot);
        const test::BulletAccelerations bt = test::bulletForwardDynamics(model, mb, ne.tau, ne.g_W);
        const double err = test::maxRelativeError(bt.q_ddot, q_ddot);
        worst = std::max(worst, err);
        EXPECT_LT(err, kRelTol) << name << ", " << sideName(s) << " stance, trial " << trial;
      }
      char buf[32];
      std::snprintf(buf, sizeof buf, "%.3e", worst);
      RecordProperty(name + "_" + sideName(s) + "_worst_rel_error", buf);
    }
  }
}

// The recursion itself on random trees (arbitrary axes, rotated joint frames, inertias that are
// not diagonal in the body frame), root fixed.
TEST(NewtonEuler, FixedRootTorquesReproduceCommandedAccelerationsOnRandomTrees) {
  std::mt19937 rng(2);
  for (std::uint32_t seed = 1; seed <= 5; ++seed) {
    // Inertias off the body axes, so the builder must find the principal frames.
    const Model model = test::withRotatedInertias(test::makeRandomTree(seed, 8 + 4 * static_cast<int>(seed)), rng);
    KinematicsData kin(model);
    NewtonEulerData ne(model);
    sim::MultiBodyModel mb = sim::buildFixedRootMultiBody(model);
    for (int trial = 0; trial < 4; ++trial) {
      const Eigen::VectorXd q = test::randomPosture(model, 400 + trial);
      const Eigen::VectorXd q_dot = test::randomVector(rng, model.nq(), 2.0);
      const Eigen::VectorXd q_ddot = test::randomVector(rng, model.nq(), 10.0);
      const Pose X_WR = test::randomPose(rng);
      forwardKinematics(model, q, X_WR, kin);
      newtonEulerFixedRoot(model, kin, q_dot, q_ddot, ne);
      sim::setBasePose(mb, X_WR);
      sim::setJointState(mb, q, q_dot);
      const test::BulletAccelerations bt = test::bulletForwardDynamics(model, mb, ne.tau, ne.g_W);
      EXPECT_LT(test::maxRelativeError(bt.q_ddot, q_ddot), kRelTol) << model.name << ", trial " << trial;
    }
  }
}

// The ground reaction wrench: a free-floating (pelvis-rooted) Bullet robot that receives the NE
// torques, gravity and the NE ground wrench on its stance foot must move exactly as commanded,
// pelvis included, i.e. with the stance foot at rest.
TEST(NewtonEuler, GroundWrenchMakesTheFloatingRobotMoveAsCommanded) {
  std::mt19937 rng(3);
  for (auto& [name, model] : test::dynamicsRobots()) {
    KinematicsData kin(model);
    NewtonEulerData ne(model);
    sim::MultiBodyModel mb = sim::buildFloatingBaseMultiBody(model);
    for (Side s : {Side::Left, Side::Right}) {
      const ReRootedTree& tree = ne.trees[index(s)];
      const int foot = model.legs[index(s)].foot_body;
      for (int trial = 0; trial < 5; ++trial) {
        const Eigen::VectorXd q = test::randomPosture(model, 500 + trial);
        const Eigen::VectorXd q_dot = test::randomVector(rng, model.nq(), 2.0);
        const Eigen::VectorXd q_ddot = test::randomVector(rng, model.nq(), 10.0);
        forwardKinematicsFixedFoot(model, q, s, test::randomPose(rng), kin);
        newtonEulerFixedFoot(model, kin, q_dot, q_ddot, s, ne);

        // Pelvis twist with the foot at rest: sum over the stance chain of the relative rotations.
        Eigen::Vector3d v_WPcom = Eigen::Vector3d::Zero();
        for (int k = tree.slot_of_body[0]; k > 0; k = tree.parent_slot[k]) {
          const int jb = tree.joint_body[k];
          const Eigen::Vector3d w_rel = tree.sign[k] * kin.z_W[jb] * q_dot[jb - 1];
          v_WPcom += w_rel.cross(kin.p_WBcom[0] - kin.X_WB[jb].p);
        }
        sim::setBasePose(mb, kin.X_WB[0]);
        mb.multibody->setBaseOmega(sim::toBullet(ne.w_W[0]));
        mb.multibody->setBaseVel(sim::toBullet(v_WPcom));
        sim::setJointState(mb, q, q_dot);
        const int foot_link = mb.link_of_body[foot];
        const Eigen::Vector3d n_WFcom = ne.ground.n_W + (ne.ground.p_W - kin.p_WBcom[foot]).cross(ne.ground.f_W);
        mb.multibody->addLinkForce(foot_link, sim::toBullet(ne.ground.f_W));
        mb.multibody->addLinkTorque(foot_link, sim::toBullet(n_WFcom));
        const test::BulletAccelerations bt = test::bulletForwardDynamics(model, mb, ne.tau, ne.g_W);

        const std::string what = name + ", " + sideName(s) + " stance, trial " + std::to_string(trial);
        EXPECT_LT(test::maxRelativeError(bt.q_ddot, q_ddot), kRelTol) << what;
        const double scale = std::max(1.0, ne.a_WBcom[0].norm());
        EXPECT_LT((bt.base_a_WCom - ne.a_WBcom[0]).norm(), kRelTol * scale) << what;
        EXPECT_LT((bt.base_alpha_W - ne.alpha_W[0]).norm(), kRelTol * std::max(1.0, ne.alpha_W[0].norm())) << what;
      }
    }
  }
}

// Static posture: the torques that hold the robot are the F-form COG Jacobian transposed times the
// weight, tau = J_WCog,F^T (M g e_z) (virtual work on V = M g z_cog(q)); the ground carries the
// weight through the COG's vertical.
TEST(NewtonEuler, StaticTorquesEqualCogJacobianTransposeTimesWeight) {
  for (auto& [name, model] : test::dynamicsRobots()) {
    KinematicsData kin(model), kin_h(model);
    NewtonEulerData ne(model);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model.nq());
    const Eigen::Vector3d weight_W(0.0, 0.0, model.total_mass_kg * kGravity_m_s2);
    std::mt19937 rng(4);
    for (Side s : {Side::Left, Side::Right}) {
      for (int trial = 0; trial < 5; ++trial) {
        const Eigen::VectorXd q = test::randomPosture(model, 600 + trial);
        const Pose X_WS = test::randomPose(rng);
        forwardKinematicsFixedFoot(model, q, s, X_WS, kin);
        newtonEulerFixedFoot(model, kin, zero, zero, s, ne);
        const std::string what = name + ", " + sideName(s) + " stance, trial " + std::to_string(trial);

        Eigen::MatrixXd J(3, model.nq());
        cogJacobian(model, kin, JacobianRoot::fixedFoot(s), J);
        const Eigen::VectorXd tau_J = J.transpose() * weight_W;
        EXPECT_LT(test::maxRelativeError(ne.tau, tau_J), 1e-9) << what << " (cogJacobian)";

        // Independent of the kinematics library's Jacobian: central differences of p_WCog.
        Eigen::Matrix3Xd J_fd(3, model.nq());
        const double h = 1e-6;
        for (int j = 0; j < model.nq(); ++j) {
          Eigen::VectorXd qp = q, qm = q;
          qp[j] += h;
          qm[j] -= h;
          forwardKinematicsFixedFoot(model, qp, s, X_WS, kin_h);
          const Eigen::Vector3d cp = kin_h.p_WCog;
          forwardKinematicsFixedFoot(model, qm, s, X_WS, kin_h);
          for (int r = 0; r < 3; ++r) J_fd(r, j) = (cp[r] - kin_h.p_WCog[r]) / (2.0 * h);
        }
        EXPECT_LT(test::maxRelativeError(ne.tau, J_fd.transpose() * weight_W), 1e-7) << what << " (differences)";

        EXPECT_LT((ne.ground.f_W - weight_W).norm(), 1e-9 * weight_W.norm()) << what;
        const Eigen::Vector3d n_expected = (kin.p_WCog - ne.ground.p_W).cross(weight_W);
        EXPECT_LT((ne.ground.n_W - n_expected).norm(), 1e-9 * weight_W.norm()) << what;
        const Eigen::Vector3d p_WS = X_WS.p;
        EXPECT_LT((ne.ground.p_W - p_WS).norm(), 1e-12) << what;
      }
    }
  }
}

// Switching the stance foot reuses the workspace: results do not depend on what ran before.
TEST(NewtonEuler, SwitchingStanceNeedsNoRebuild) {
  const Model model = test::makeTestBiped();
  std::mt19937 rng(5);
  KinematicsData kin(model);
  NewtonEulerData shared(model);
  const Eigen::VectorXd q = test::randomPosture(model, 700);
  const Eigen::VectorXd q_dot = test::randomVector(rng, model.nq(), 2.0);
  const Eigen::VectorXd q_ddot = test::randomVector(rng, model.nq(), 10.0);
  for (Side s : {Side::Left, Side::Right, Side::Left}) {
    forwardKinematicsFixedFoot(model, q, s, Pose::Identity(), kin);
    newtonEulerFixedFoot(model, kin, q_dot, q_ddot, s, shared);
    NewtonEulerData fresh(model);
    newtonEulerFixedFoot(model, kin, q_dot, q_ddot, s, fresh);
    EXPECT_EQ(shared.tau, fresh.tau) << sideName(s);
    EXPECT_EQ(shared.ground.f_W, fresh.ground.f_W) << sideName(s);
    EXPECT_EQ(shared.ground.n_W, fresh.ground.n_W) << sideName(s);
  }
}

TEST(NewtonEuler, RejectsBadInput) {
  const Model model = test::makeTestBiped();
  KinematicsData kin(model);
  NewtonEulerData ne(model);
  forwardKinematicsFixedFoot(model, Eigen::VectorXd::Zero(model.nq()), Side::Left, Pose::Identity(), kin);
  const Eigen::VectorXd ok = Eigen::VectorXd::Zero(model.nq()), bad = Eigen::VectorXd::Zero(model.nq() + 1);
  try {
    newtonEulerFixedFoot(model, kin, bad, ok, Side::Left, ne);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("q_dot"), std::string::npos) << e.what();
  }
  EXPECT_THROW(newtonEulerFixedFoot(model, kin, ok, bad, Side::Right, ne), std::invalid_argument);
  const Model tree = test::makeRandomTree(1, 5);
  KinematicsData kin_tree(tree);
  NewtonEulerData ne_tree(tree);
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(tree.nq());
  try {
    newtonEulerFixedFoot(tree, kin_tree, z, z, Side::Left, ne_tree);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no legs"), std::string::npos) << e.what();
  }
  EXPECT_THROW(newtonEulerFixedRoot(model, kin_tree, ok, ok, ne), std::invalid_argument);
}

}  // namespace
}  // namespace walk
