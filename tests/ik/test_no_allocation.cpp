// solve() allocates nothing on success: global operator new is counted in this test binary.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <new>

#include "ik_test_robots.hpp"
#include "ik_test_setup.hpp"

namespace {
std::atomic<long> g_allocations{0};
}

void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace walk::ik {
namespace {

TEST(WholeBodyIkAllocation, ASolvedSampleAllocatesNothing) {
  for (const Model* model : {&test::smallRobot(), &test::adultRobot()}) {
    const test::Standing s = test::standing(*model);
    const TaskSet tasks = makeBipedTaskSet(*model, {});
    for (const IkMethod m : {IkMethod::Rdls, IkMethod::Wln, IkMethod::Rwln}) {
      IkOptions o;
      o.method = m;
      o.manipulability_threshold = 1e-12;
      WholeBodyIk ik(*model, tasks, o);
      std::vector<IkTaskTarget> targets = test::targetsAt(*model, tasks, s.posture.q, Side::Left, s.posture.X_WSole[0]);
      targets[1].p_W += Eigen::Vector3d(0.0005, 0.0, 0.0002);
      Eigen::VectorXd q = s.posture.q;
      IkRequest req = s.request(targets);
      req.q_prev = &s.posture.q;
      ik.solve(req, q);  // warm-up
      q = s.posture.q;
      const long before = g_allocations.load();
      const IkResult& r = ik.solve(req, q);
      const long after = g_allocations.load();
      ASSERT_TRUE(r.success()) << r.message;
      EXPECT_EQ(after - before, 0) << model->name << " " << ikMethodName(m);
    }
  }
}

}  // namespace
}  // namespace walk::ik
