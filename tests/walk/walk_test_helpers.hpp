#pragma once
// Robots, plans and the gait -> IK -> Newton-Euler pipeline for the walk tests.
#include <cstdio>
#include <map>
#include <string>
#include <vector>

#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/terrain_gait_options.hpp"
#include "walk/gait/walk_plan_dynamics.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/gait/zmp_dynamics_filter.hpp"
#include "walk/model/urdf_loader.hpp"

namespace walk::gait::test {

// The library's terrain presets (terrain_gait_options.hpp), as the walk tests name them.
using gait::stairsGaitOptions;
using gait::terrainGaitOptions;

inline const Model& robot(const std::string& name) {
  static std::map<std::string, Model> models;
  auto it = models.find(name);
  if (it == models.end()) it = models.emplace(name, loadUrdf(robotUrdfPath(name))).first;
  return it->second;
}

inline std::string planPath(const std::string& file) { return std::string(WALK_SOURCE_DIR) + "/scenarios/plans/" + file; }

using gait::fingerJoints;  // walk_planner.hpp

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

// The planner settings: the small robot's (hand tasks on) without the z angular-momentum row
// (with it the waist pitch reaches +1.0 rad on the way up and that row stops converging).
// The adult's fingers are locked (IkOptions::locked_joints): no task needs them, and without the
// L_z row nothing else holds them, so the COG rows swing them at tens of thousands of rad/s^2.
inline WalkPlannerOptions stairsPlannerOptions(const std::string& robot_name) {
  WalkPlannerOptions o = walkOptionsFor(robot_name);
  o.angular_momentum_task = false;
  o.ik.locked_joints = fingerJoints(robot(robot_name));
  return o;
}

struct Walk {
  GaitLimits limits;
  GaitTrajectory gait;
  WalkPlan plan;
  // Filled by runFilteredWalk only: the best pass's dynamics and every pass's statistics.
  WalkDynamics dynamics;
  std::vector<ZmpFilterPass> filter_passes;
  int best_pass = 0;
  double reference_min_margin_m = 0.0;
  int reference_samples_moved = 0;
};

inline Walk runWalk(const Model& model, const FootstepPlan& footsteps, const WalkPlannerOptions& options = {},
                    const GaitOptions& gait_options = {}) {
  Walk w;
  w.limits = gaitLimitsFromModel(model);
  w.gait = GaitGenerator(w.limits, gait_options).generate(footsteps);
  w.plan = WalkPlanner(model, options).plan(w.gait);
  return w;
}

// The same pipeline followed by the multibody ZMP filter (zmp_dynamics_filter.hpp): the gait and
// plan of its best pass. The flat walks' true ZMP is inside at pass 0, so it stops there.
inline Walk runFilteredWalk(const Model& model, const FootstepPlan& footsteps, const WalkPlannerOptions& options,
                            const GaitOptions& gait_options, const ZmpDynamicsFilterOptions& filter_options = {}) {
  Walk w;
  w.limits = gaitLimitsFromModel(model);
  const GaitGenerator generator(w.limits, gait_options);
  const WalkPlanner planner(model, options);
  ZmpDynamicsFilterResult r =
      ZmpDynamicsFilter(model, w.limits, generator, planner, filter_options).run(generator.generate(footsteps));
  w.gait = std::move(r.gait);
  w.plan = std::move(r.plan);
  w.dynamics = std::move(r.dynamics);
  w.filter_passes = std::move(r.passes);
  w.best_pass = r.best_pass;
  w.reference_min_margin_m = r.reference_min_margin_m;
  w.reference_samples_moved = r.reference_samples_moved;
  return w;
}

// One line per filter pass (docs/IK.md, "Multibody ZMP filter").
inline void printFilterPasses(const std::string& name, const Walk& w) {
  std::printf("%s: reference ZMP min margin %.2f mm (target moved inside at %d samples); best pass %d\n", name.c_str(),
              w.reference_min_margin_m * 1e3, w.reference_samples_moved, w.best_pass);
  for (const ZmpFilterPass& p : w.filter_passes) {
    if (!p.ik_success) {
      std::printf("  pass %d: IK failed: %s\n", p.pass, p.ik_message.c_str());
      continue;
    }
    std::printf("  pass %d: min margin %.2f mm (sample %zu, t = %.3f s), %d samples outside, max |e| %.2f mm, "
                "RMS |e| %.2f mm, max |shift| %.2f mm\n",
                p.pass, p.min_margin_m * 1e3, p.worst_sample, p.worst_t_s, p.samples_outside, p.max_error_m * 1e3,
                p.rms_error_m * 1e3, p.max_shift_m * 1e3);
  }
}

}  // namespace walk::gait::test
