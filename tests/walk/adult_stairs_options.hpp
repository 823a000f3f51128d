#pragma once
// The options the adult's 3 stairs of 15 cm (scenarios/plans/adult_stairs.yaml) are planned with,
// shared by AdultStairs.* (test_adult_stairs.cpp) and EveryWalk's adult_stairs case
// (test_walk_plan.cpp): the library's stairs presets (walk/gait/terrain_gait_options.hpp, where
// each option's reason is). Why the walk needs them: docs/FOOTSTEP_PLAN.md "Adult stairs:
// geometry" and docs/IK.md "Adult stairs: where the true ZMP left".
#include "walk_test_helpers.hpp"

namespace walk::gait::test {

// stairsGaitOptions + the toe-line crossing, the heel lift tied to it, the lower lift and the
// slower swing rise (gait::toeRollStairsGaitOptions).
inline GaitOptions adultStairsGaitOptions() { return gait::toeRollStairsGaitOptions("adult"); }

// The adult's planner settings (walkOptionsFor: WLN without the direction switch) without the L_z
// row, fingers locked, with the null-space posture objective (gait::noMomentumRowPlannerOptions).
inline WalkPlannerOptions adultStairsPlannerOptions(const Model& model) {
  return gait::noMomentumRowPlannerOptions(model, walkOptionsFor("adult"));
}

// The damped multibody ZMP filter (gait::dampedZmpFilterOptions).
inline ZmpDynamicsFilterOptions adultStairsFilterOptions() { return gait::dampedZmpFilterOptions(); }

}  // namespace walk::gait::test
