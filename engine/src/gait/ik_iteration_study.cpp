#include "walk/gait/ik_iteration_study.hpp"

#include <algorithm>
#include <cstdio>
#include <stdexcept>

#include "walk/gait/sample_ik_targets.hpp"
#include "walk/ik/whole_body_ik.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/global_jacobian.hpp"

namespace walk::gait {

IkIterationCount countIkIterations(const Model& model, const GaitTrajectory& gait, const WalkPlan& plan,
                                   ik::JacobianForm form, double tolerance_m, double leg_length_m, bool hands) {
  if (plan.size() != gait.samples.size() || plan.size() < 2)
    throw std::invalid_argument("countIkIterations: the plan has " + std::to_string(plan.size()) +
                                " samples, the gait " + std::to_string(gait.samples.size()) + " (need equal, >= 2)");
  if (!(tolerance_m > 0.0) || !(leg_length_m > 0.0))
    throw std::invalid_argument("countIkIterations: tolerance_m and leg_length_m must be > 0");
  std::vector<std::string> limbs;
  if (hands)
    for (const char* f : {"l_hand", "r_hand"})
      if (model.frameIndex(f) >= 0) limbs.push_back(f);
  // (3-39) without the momentum row: stance orientation, swing pose, hands, COG.
  const GaitTasks gt = makeGaitTasks(model, limbs, false, 0.0);
  const TaskSet& tasks = gt.tasks;
  const int n_limbs = gt.layout.n_limbs;
  const std::vector<Eigen::Vector3d> no_offsets(static_cast<std::size_t>(n_limbs), Eigen::Vector3d::Zero());
  ik::IkOptions o;
  o.form = form;
  o.min_iterations = 0;
  o.position_tolerance_m = tolerance_m;
  o.orientation_tolerance_rad = tolerance_m / leg_length_m;
  o.max_iterations = 200;
  ik::WholeBodyIk solver(model, tasks, o);
  std::vector<ik::IkTaskTarget> targets(tasks.tasks.size());
  KinematicsData kin(model);
  IkIterationCount out;
  const int n_steps = static_cast<int>(gait.footholds.size()) - 1;
  out.per_step.assign(std::max(n_steps, 0) + 2, 0);
  out.per_sample.reserve(plan.size() - 1);
  Eigen::VectorXd q = plan.q[0];
  for (std::size_t k = 1; k < plan.size(); ++k) {
    const GaitSample& s = gait.samples[k];
    setSampleIkTargets(model, gt.layout, s, plannedPlacement(s), 0.0, kin, no_offsets, targets);
    if (n_limbs > 0) {  // the hands where the plan has them
      forwardKinematicsFixedFoot(model, plan.q[k], plan.stance[k], plan.X_WStance[k], kin);
      for (int l = 0; l < n_limbs; ++l) targets[2 + l].p_W = kin.X_WF[tasks.tasks[2 + l].frame].p;
    }
    const ik::IkResult& r = solver.solve(sampleIkRequest(s, targets, gait.dt_s), q);
    if (!r.success()) ++out.failed_samples;
    if (!r.success() && out.success) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "%s, sample %zu (t = %.3f s): ", ik::jacobianFormName(form), k, s.t_s);
      out.success = false;
      out.message = buf + r.message;
    }
    out.total += r.iterations;
    ++out.samples;
    out.per_sample.push_back(r.iterations);
    out.max_per_sample = std::max(out.max_per_sample, r.iterations);
    if (s.step >= 2) out.max_after_two_steps = std::max(out.max_after_two_steps, r.iterations);
    const int slot = std::clamp(s.step + 1, 0, static_cast<int>(out.per_step.size()) - 1);
    out.per_step[slot] += r.iterations;
  }
  return out;
}

}  // namespace walk::gait
