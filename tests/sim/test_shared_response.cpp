// The shared-response solver rows (WorldParams::shared_mass_matrix_rows): the inverse joint-space
// inertia from the composite-rigid-body algorithm equals Bullet's articulated-body responses, every
// row's velocity response equals Bullet's calcAccelerationDeltasMultiDof of its Jacobian, and a
// world built with shared rows follows the same trajectory as one built with Bullet's own rows.
#include <gtest/gtest.h>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>

#include "sim_test_helpers.hpp"
#include "test_models.hpp"
#include "walk/sim/multibody_response.hpp"
#include "walk/sim/shared_response_solver.hpp"

namespace walk::sim {
namespace {

double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  return (a - b).cwiseAbs().maxCoeff() / b.cwiseAbs().maxCoeff();
}

// Both methods on the same configuration: Bullet's ABA needs its forward-dynamics pass first
// (calcAccelerationDeltasMultiDof reuses its articulated inertias).
void expectMethodsAgree(MultiBodyModel& mb, const Eigen::VectorXd& q, const Pose& X_WPelvis, const std::string& what) {
  setJointState(mb, q, Eigen::VectorXd::Zero(q.size()));
  setBasePose(mb, X_WPelvis);
  btMultiBody& m = *mb.multibody;
  btAlignedObjectArray<btScalar> r;
  btAlignedObjectArray<btVector3> v;
  btAlignedObjectArray<btMatrix3x3> mat;
  m.computeAccelerationsArticulatedBodyAlgorithmMultiDof(0.0, r, v, mat, false, false, false);
  MultiBodyResponse crba(&m, MassMatrixMethod::CompositeRigidBody);
  MultiBodyResponse bullet(&m, MassMatrixMethod::BulletUnitImpulses);
  crba.update();
  bullet.update();
  const Eigen::MatrixXd& B = bullet.inverseMass();
  EXPECT_LT((B - B.transpose()).cwiseAbs().maxCoeff() / B.cwiseAbs().maxCoeff(), 1e-9) << what << ": Bullet's M^-1";
  EXPECT_LT(relativeError(crba.inverseMass(), B), 1e-9) << what;
  // The response of a dense generalized force, through apply().
  Eigen::VectorXd f = Eigen::VectorXd::LinSpaced(crba.size(), -1.0, 2.0), d(crba.size());
  crba.apply(f.data(), d.data());
  EXPECT_LT(relativeError(d, B * f), 1e-9) << what;
}

TEST(MultiBodyResponse, CompositeRigidBodyEqualsBulletsArticulatedResponses) {
  for (const std::string name : {"small", "adult"}) {
    const Model& model = test::robot(name);
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      const Eigen::VectorXd q = walk::test::randomPosture(model, seed);
      Pose X;
      X.R = Eigen::AngleAxisd(0.3 * seed, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
      X.p = Eigen::Vector3d(0.1, -0.2, 0.5);
      MultiBodyModel floating = buildFloatingBaseMultiBody(model);
      expectMethodsAgree(floating, q, X, name + " floating, seed " + std::to_string(seed));
      MultiBodyModel fixed = buildFixedRootMultiBody(model);
      expectMethodsAgree(fixed, q, X, name + " fixed base, seed " + std::to_string(seed));
    }
  }
}

TEST(SharedRows, EveryRowsResponseEqualsBulletsCalcAccelerationDeltas) {
  for (const std::string name : {"small", "adult"}) {
    const Model& model = test::robot(name);
    test::StandingRig rig(model);
    ASSERT_NE(rig.world.sharedResponseSolver(), nullptr);
    SharedResponseSolver& solver = *rig.world.sharedResponseSolver();
    solver.setVerifyResponses(true);
    rig.run(0.3);  // landing on the ground and settling: contacts appear, servo and limit rows
    EXPECT_GT(solver.sharedContactRows(), 0) << name;
    EXPECT_GT(solver.verifiedRows(), 1000) << name;
    EXPECT_LT(solver.maxResponseError(), 1e-9) << name;
    // One M^-1 per step.
    EXPECT_EQ(rig.world.sharedResponse()->updates(), static_cast<int>(std::lround(0.3 / rig.world.dt()))) << name;
    std::printf("%s: %ld rows checked, largest relative response difference %.2e\n", name.c_str(),
                solver.verifiedRows(), solver.maxResponseError());
  }
}

struct Lockstep {
  double pelvis_m = 0.0, joint_rad = 0.0, force_N = 0.0;
};

// Two worlds from the same state, Bullet's rows and shared rows, stepped together.
Lockstep runLockstep(const Model& model, double duration_s, const Eigen::Vector3d& push_v_WP, bool articulated_warm_start,
                     MassMatrixMethod method) {
  WorldParams bullet_params;
  bullet_params.shared_mass_matrix_rows = false;
  WorldParams shared_params;
  shared_params.mass_matrix_method = method;
  test::StandingRig a(model, terrain::Terrain(), bullet_params);
  test::StandingRig b(model, terrain::Terrain(), shared_params);
  for (test::StandingRig* rig : {&a, &b}) {
    if (articulated_warm_start) rig->world.bullet().getSolverInfo().m_solverMode |= SOLVER_USE_ARTICULATED_WARMSTARTING;
    Eigen::VectorXd q(model.nq()), q_dot(model.nq());
    rig->world.jointState(q, q_dot);
    rig->world.setRobotState(q, q_dot, rig->world.pelvisPose(), push_v_WP);
  }
  Lockstep d;
  Eigen::VectorXd qa(model.nq()), qda(model.nq()), qb(model.nq()), qdb(model.nq());
  const int steps = static_cast<int>(std::lround(duration_s / a.runner->controlPeriod_s()));
  for (int i = 0; i < steps; ++i) {
    a.runner->runCycle();
    b.runner->runCycle();
    a.world.jointState(qa, qda);
    b.world.jointState(qb, qdb);
    d.pelvis_m = std::max(d.pelvis_m, (a.world.pelvisPose().p - b.world.pelvisPose().p).norm());
    d.joint_rad = std::max(d.joint_rad, (qa - qb).cwiseAbs().maxCoeff());
    d.force_N = std::max(d.force_N, (a.world.totalRobotContactForce_W() - b.world.totalRobotContactForce_W()).norm());
  }
  return d;
}

TEST(SharedRows, StandingFollowsBulletsTrajectory) {
  for (const std::string name : {"small", "adult"}) {
    for (const MassMatrixMethod method : {MassMatrixMethod::CompositeRigidBody, MassMatrixMethod::BulletUnitImpulses}) {
      const Lockstep d = runLockstep(test::robot(name), 1.0, Eigen::Vector3d::Zero(), false, method);
      const char* m = method == MassMatrixMethod::CompositeRigidBody ? "crba" : "unit impulses";
      std::printf("%s (%s), 1 s standing: pelvis %.2e m, joints %.2e rad, contact force %.2e N\n", name.c_str(), m,
                  d.pelvis_m, d.joint_rad, d.force_N);
      EXPECT_LT(d.pelvis_m, 1e-9) << name << " " << m;
      EXPECT_LT(d.joint_rad, 1e-8) << name << " " << m;
      EXPECT_LT(d.force_N, 1e-6 * test::robot(name).total_mass_kg * 9.81) << name << " " << m;
    }
  }
}

// A shove (contacts sliding, lifting and coming back) and Bullet's articulated warm starting
// (warm-started contact and joint rows): the same trajectory while it lasts.
TEST(SharedRows, PushedAndWarmStartedFollowBulletsTrajectory) {
  const Model& model = test::robot("small");
  const Lockstep pushed = runLockstep(model, 0.25, Eigen::Vector3d(0.6, 0.3, 0.0), false, MassMatrixMethod::CompositeRigidBody);
  std::printf("small pushed 0.25 s: pelvis %.2e m, joints %.2e rad, contact force %.2e N\n", pushed.pelvis_m,
              pushed.joint_rad, pushed.force_N);
  EXPECT_LT(pushed.pelvis_m, 1e-8);
  EXPECT_LT(pushed.joint_rad, 1e-7);
  const Lockstep warm = runLockstep(model, 0.5, Eigen::Vector3d::Zero(), true, MassMatrixMethod::CompositeRigidBody);
  std::printf("small warm-started 0.5 s: pelvis %.2e m, joints %.2e rad, contact force %.2e N\n", warm.pelvis_m,
              warm.joint_rad, warm.force_N);
  EXPECT_LT(warm.pelvis_m, 1e-9);
  EXPECT_LT(warm.joint_rad, 1e-8);
}

}  // namespace
}  // namespace walk::sim
