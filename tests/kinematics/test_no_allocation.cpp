// The hot path allocates nothing after construction: forward kinematics, every Jacobian of
// (3-38)/(3-39) assembled into a preallocated matrix, and the link-by-link momentum.
// Counted by interposing malloc/calloc/realloc in this test executable (glibc's __libc_*
// do the work); Eigen's dynamic matrices and operator new both allocate through malloc.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>

#include <Eigen/Core>

#include "robots.hpp"
#include "test_models.hpp"
#include "walk/kinematics/global_jacobian.hpp"
#include "walk/kinematics/momentum.hpp"

extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void __libc_free(void*);
}

namespace {
std::atomic<long> g_allocations{0};
}

extern "C" void* malloc(std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(size);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t size) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, size);
}
extern "C" void free(void* p) { __libc_free(p); }

using namespace walk;

TEST(NoAllocation, CounterSeesEigenAllocations) {
  const long before = g_allocations.load();
  Eigen::MatrixXd probe = Eigen::MatrixXd::Random(7, 9);
  EXPECT_GT(g_allocations.load(), before);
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
  const long before = g_allocations.load();
  for (Side s : {Side::Left, Side::Right}) {
    forwardKinematicsFixedFoot(m, q, s, Pose::Identity(), kin);
    assembleGlobalJacobian(m, kin, JacobianRoot::fixedFoot(s), tasks, ws, J);
    linkMomentum(m, kin, JacobianRoot::fixedFoot(s), v, vel);
  }
  forwardKinematics(m, q, Pose::Identity(), kin);
  assembleGlobalJacobian(m, kin, JacobianRoot::floatingBase(), tasks, ws, J_fb);
  linkMomentum(m, kin, JacobianRoot::floatingBase(), v_fb, vel);
  EXPECT_EQ(g_allocations.load() - before, 0);
}
