// The hot path allocates nothing after construction: forward kinematics, every Jacobian of
// (3-38)/(3-39) assembled into a preallocated matrix, and the link-by-link momentum.
// Counted by tests/support/allocation_counter (malloc, calloc and realloc interposed;
// Eigen's dynamic matrices and operator new both allocate through malloc).
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <atomic>
#include <cstddef>

#include <Eigen/Core>

#include "robots.hpp"
#include "test_models.hpp"
#include "walk/kinematics/global_jacobian.hpp"
#include "walk/kinematics/momentum.hpp"


using namespace walk;

TEST(NoAllocation, CounterSeesEigenAllocations) {
  const long before = walk::test::allocationCount();
  Eigen::MatrixXd probe = Eigen::MatrixXd::Random(7, 9);
  EXPECT_GT(walk::test::allocationCount(), before);
  EXPECT_NE(probe.data(), nullptr);
}

TEST(NoAllocation, FkJacobiansAndMomentumAfterConstruction) {
  const Model& m = test::adultRobot();
  TaskSet tasks = makeBipedTaskSet(m);
  tasks.tasks.push_back({TaskKind::LinearMomentum, -1, -1, 1.0, "P"});
  tasks.tasks.push_back({TaskKind::AngularMomentum, -1, -1, 1.0, "L"});
  KinematicsData kin(m);
  GlobalJacobianWorkspace ws(m);
  BodyVelocityData vel(m);
  Eigen::MatrixXd J(tasks.rows(), m.nq()), J_fb(tasks.rows(), m.nq() + 6);
  const Eigen::VectorXd q = test::randomPosture(m, 1);
  const Eigen::VectorXd v = Eigen::VectorXd::Ones(m.nq()), v_fb = Eigen::VectorXd::Ones(m.nq() + 6);
  const long before = walk::test::allocationCount();
  for (Side s : {Side::Left, Side::Right}) {
    forwardKinematicsFixedFoot(m, q, s, Pose::Identity(), kin);
    assembleGlobalJacobian(m, kin, JacobianRoot::fixedFoot(s), tasks, ws, J);
    linkMomentum(m, kin, JacobianRoot::fixedFoot(s), v, vel);
  }
  forwardKinematics(m, q, Pose::Identity(), kin);
  assembleGlobalJacobian(m, kin, JacobianRoot::floatingBase(), tasks, ws, J_fb);
  linkMomentum(m, kin, JacobianRoot::floatingBase(), v_fb, vel);
  EXPECT_EQ(walk::test::allocationCount() - before, 0);
}
