#pragma once
// Shared set-up of the cog_opt tests: the adult robot and Table 5-1's walk.
#include <string>

#include "robots.hpp"
#include "walk/gait/footstep_plan.hpp"

namespace walk::test {

inline std::string table51PlanPath() { return std::string(WALK_SOURCE_DIR) + "/scenarios/plans/adult_table_5_1.yaml"; }

inline const gait::FootstepPlan& table51Plan() {
  static const gait::FootstepPlan p = gait::loadFootstepPlan(table51PlanPath());
  return p;
}

}  // namespace walk::test
