// The whole control cycle of a closed-loop walk does not allocate after start-up (issue 21: the
// throughput work keeps the loop's rule): the controller's update and the cycle's 5 physics steps
// (servo rows, contact rows from the shared M^-1, the solver's iterations, sensors), counted
// apart, through a whole flat walk of each robot after the first 40 cycles (Bullet's arrays reach
// their size with the contact set of double support).
#include <gtest/gtest.h>

#include <cstdio>

#include "allocation_counter.hpp"
#include "control_test_helpers.hpp"

namespace walk::control::test {
namespace {

struct CycleAllocations {
  long controller = 0;
  long physics = 0;
  int cycles = 0;
};

CycleAllocations walkCounting(const char* robot) {
  WalkSetup setup;
  setup.plan_file = planPath(std::string(robot) + "_flat_10.yaml");
  setup.sim_model = std::string(robot) == "small" ? &walk::test::smallRobot() : &walk::test::adultRobot();
  WalkRig rig(setup);
  for (int i = 0; i < 40; ++i) rig.cycle();
  CycleAllocations out;
  while (rig.controller.running() && !rig.fall->fallen()) {
    rig.motors.read(rig.state);
    out.controller +=
        walk::test::allocationsDuring([&] { rig.controller.update(rig.state, rig.sensors->readings(), rig.command); });
    out.physics += walk::test::allocationsDuring([&] {
      rig.motors.write(rig.command);
      rig.runner->runCycle();
    });
    ++out.cycles;
  }
  EXPECT_FALSE(rig.fall->fallen()) << robot;
  EXPECT_FALSE(rig.controller.failed()) << rig.controller.error();
  return out;
}

class CycleAllocation : public ::testing::TestWithParam<const char*> {};

TEST_P(CycleAllocation, AWholeWalksCyclesDoNotAllocateAfterStartUp) {
  const CycleAllocations a = walkCounting(GetParam());
  std::printf("%s: %d cycles, allocations: controller %ld, physics %ld\n", GetParam(), a.cycles, a.controller,
              a.physics);
  EXPECT_GT(a.cycles, 1000) << "the walk ended early";
  EXPECT_EQ(a.controller, 0);
  EXPECT_EQ(a.physics, 0);
}

INSTANTIATE_TEST_SUITE_P(Robots, CycleAllocation, ::testing::Values("small", "adult"),
                         [](const auto& info) { return std::string(info.param); });

}  // namespace
}  // namespace walk::control::test
