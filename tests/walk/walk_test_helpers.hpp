#pragma once
// Robots, plans and the gait -> IK -> Newton-Euler pipeline for the walk tests.
#include <map>
#include <string>

#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/walk_plan_dynamics.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/model/urdf_loader.hpp"

namespace walk::gait::test {

inline const Model& robot(const std::string& name) {
  static std::map<std::string, Model> models;
  auto it = models.find(name);
  if (it == models.end()) it = models.emplace(name, loadUrdf(robotUrdfPath(name))).first;
  return it->second;
}

inline std::string planPath(const std::string& file) { return std::string(WALK_SOURCE_DIR) + "/scenarios/plans/" + file; }

// The planner settings of each robot's walks, in one place (docs/IK.md, "Open"):
//  - small: the hand tasks on (its true ZMP leaves the support by 1.45 mm on the flat walk
//    without them);
//  - adult: WLN weights 1 + |dH/dq| without Chan & Dubey's direction switch (with the switch its
//    weights jump near a limit, the joint trajectory jitters and the true ZMP spikes).
inline WalkPlannerOptions walkOptionsFor(const std::string& robot_name) {
  WalkPlannerOptions o;
  if (robot_name == "small") o.limb_frames = {"l_hand", "r_hand"};
  if (robot_name == "adult") o.ik.wln_direction_rule = false;
  return o;
}

// Gait settings of the stairs and slope walks (docs/IK.md, "Per walk"): the trailing foot's
// heel lift (toe-off) and, on ramps, the slope-following swing. The adult's slope steps (0.2-0.25 m,
// under 0.9 foot lengths) lift the heel from half a foot length behind. The flat walks use the
// defaults (neither triggers there).
inline GaitOptions terrainGaitOptions(const std::string& robot_name) {
  GaitOptions o;
  o.heel_lift.enabled = true;
  if (robot_name == "adult") o.heel_lift.min_behind_fraction = 0.5;
  o.swing.follow_slope = true;
  return o;
}

struct Walk {
  GaitLimits limits;
  GaitTrajectory gait;
  WalkPlan plan;
};

inline Walk runWalk(const Model& model, const FootstepPlan& footsteps, const WalkPlannerOptions& options = {},
                    const GaitOptions& gait_options = {}) {
  Walk w;
  w.limits = gaitLimitsFromModel(model);
  w.gait = GaitGenerator(w.limits, gait_options).generate(footsteps);
  w.plan = WalkPlanner(model, options).plan(w.gait);
  return w;
}

}  // namespace walk::gait::test
