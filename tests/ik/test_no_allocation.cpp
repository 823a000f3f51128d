// solve() allocates nothing on success (malloc is counted: tests/support/allocation_counter).
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include "robots.hpp"
#include "ik_test_setup.hpp"


namespace walk::ik {
namespace {

TEST(WholeBodyIkAllocation, ASolvedSampleAllocatesNothing) {
  for (const Model* model : {&walk::test::smallRobot(), &walk::test::adultRobot()}) {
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
      const long before = walk::test::allocationCount();
      const IkResult& r = ik.solve(req, q);
      const long after = walk::test::allocationCount();
      ASSERT_TRUE(r.success()) << r.message;
      EXPECT_EQ(after - before, 0) << model->name << " " << ikMethodName(m);
    }
  }
}

}  // namespace
}  // namespace walk::ik
