// Fall and stop reasons in the user's terms (walk_context.hpp): the per-step contexts the server's
// session copies in its control loop say the same as walkContext, and a gait without its steps (a
// spliced gait) names the foot that moves from the footholds.
#include <gtest/gtest.h>

#include <string>

#include "walk/model/urdf_loader.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/scenario/scenario_run.hpp"
#include "walk/scenario/walk_context.hpp"

namespace walk::scenario {
namespace {

struct StairsWalk {
  Scenario s;
  Model model;
  gait::GaitLimits limits;
  ScenarioWalk w;
};

const StairsWalk& smallStairs() {
  static const StairsWalk walk = [] {
    StairsWalk out;
    out.s = loadScenario(scenarioDir() + "/small_stairs.yaml");
    out.model = loadRobot(out.s.robot);
    out.limits = scenarioGaitLimits(out.s, out.model);
    out.w = scenarioWalk(out.s, out.limits);
    return out;
  }();
  return walk;
}

// The middle of the first SSP of a step changing height by more than 1 cm.
double firstStepUpMiddle(const gait::GaitTrajectory& g, int* step) {
  for (const gait::SupportInterval& iv : g.schedule.intervals()) {
    if (iv.phase != gait::SupportPhase::ssp || iv.step < 0) continue;
    const auto& before = g.footholds[static_cast<std::size_t>(iv.step)];
    const auto& after = g.footholds[static_cast<std::size_t>(iv.step + 1)];
    for (int side = 0; side < 2; ++side)
      if (after[side].p.z() - before[side].p.z() > 0.01) {
        *step = iv.step;
        return 0.5 * (iv.t0_s + iv.t1_s);
      }
  }
  return -1.0;
}

TEST(StepContexts, DescribeCopiesTheWalkContextAndAdviceOfTheStep) {
  const StairsWalk& sw = smallStairs();
  const StepContexts c = stepContexts(sw.w.gait, sw.w.plan, sw.w.plan.terrain, sw.limits);
  ASSERT_EQ(c.in_air.size(), sw.w.gait.footholds.size() - 1);
  int step = -1;
  const double t = firstStepUpMiddle(sw.w.gait, &step);
  ASSERT_GE(t, 0.0) << "small_stairs has no step up";
  char text[600];
  c.describe(sw.w.gait, t, text, sizeof text);
  const std::string expected = walkContext(sw.w.gait, sw.w.plan, sw.w.plan.terrain, sw.limits, t) + "; " +
                               walkAdvice(sw.w.gait, sw.w.plan, sw.limits, t);
  EXPECT_EQ(std::string(text), expected);
  EXPECT_NE(std::string(text).find("step " + std::to_string(step + 1) + " of "), std::string::npos) << text;
  EXPECT_NE(std::string(text).find("in the air): a step up of 3.0 cm"), std::string::npos) << text;
  // Truncated to the buffer, never past it.
  char small[16];
  c.describe(sw.w.gait, t, small, sizeof small);
  EXPECT_EQ(std::string(small), expected.substr(0, sizeof small - 1));
  // Before the first step.
  c.describe(sw.w.gait, 0.0, text, sizeof text);
  EXPECT_NE(std::string(text).find("in the initial double support"), std::string::npos) << text;
}

TEST(StepContexts, WithoutItsStepsTheMovingFootComesFromTheFootholds) {
  const StairsWalk& sw = smallStairs();
  gait::FootstepPlan no_steps;
  const StepContexts with = stepContexts(sw.w.gait, sw.w.plan, sw.w.plan.terrain, sw.limits);
  const StepContexts without = stepContexts(sw.w.gait, no_steps, sw.w.plan.terrain, sw.limits);
  ASSERT_EQ(with.in_air.size(), without.in_air.size());
  for (std::size_t i = 0; i < with.in_air.size(); ++i) {
    EXPECT_EQ(with.in_air[i], without.in_air[i]) << "step " << i;
    EXPECT_EQ(with.landed[i], without.landed[i]) << "step " << i;
  }
}

}  // namespace
}  // namespace walk::scenario
