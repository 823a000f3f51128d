#include "walk/gait/walk_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "walk/gait/sample_ik_targets.hpp"
#include "walk/ik/initial_posture.hpp"
#include "walk/ik/whole_body_ik.hpp"
#include "walk/kinematics/global_jacobian.hpp"

namespace walk::gait {

WalkPlanner::WalkPlanner(const Model& model, WalkPlannerOptions options) : model_(&model), options_(std::move(options)) {
  if (!model.hasLegs()) throw std::invalid_argument("WalkPlanner: robot '" + model.name + "' has no legs");
  for (const std::string& f : options_.limb_frames)
    if (model.frameIndex(f) < 0 && model.bodyIndex(f) < 0)
      throw std::invalid_argument("WalkPlanner: robot '" + model.name + "' has no frame or body '" + f + "'");
}

std::vector<int> fingerJoints(const Model& model) {
  std::vector<int> out;
  for (int i = 0; i < model.nq(); ++i) {
    const std::string& n = model.bodies[Model::bodyOfQ(i)].joint_name;
    for (const char* f : {"_thumb_", "_index_", "_middle_", "_ring_", "_little_"})
      if (n.find(f) != std::string::npos) {
        out.push_back(i);
        break;
      }
  }
  return out;
}

WalkPlan WalkPlanner::plan(const GaitTrajectory& gait) const {
  const Model& model = *model_;
  WalkPlan out;
  out.dt_s = gait.dt_s;
  if (gait.samples.empty()) return out;
  // Task set (3-39): stance orientation, swing pose, limbs, COG, [L_z] (sample_ik_targets.hpp).
  const GaitTasks gt = makeGaitTasks(model, options_.limb_frames, options_.angular_momentum_task,
                                     options_.angular_momentum_weight);
  const TaskSet& tasks = gt.tasks;
  const int n_limbs = gt.layout.n_limbs;
  ik::WholeBodyIk solver(model, tasks, options_.ik);
  std::vector<ik::IkTaskTarget> targets(tasks.tasks.size());
  std::vector<Eigen::Vector3d> limb_offset_P(n_limbs, Eigen::Vector3d::Zero());  // pelvis-heading frame

  // prev: the sample before (nullptr for the first), for the heading rate of the L_z spin term.
  auto setTargets = [&](const GaitSample& s, const GaitSample* prev) {
    const double yaw_rate = prev != nullptr ? headingRate(*prev, s, gait.dt_s) : 0.0;
    setSampleIkTargets(model, gt.layout, s, plannedPlacement(s), yaw_rate, solver.kinematics(),
                       limb_offset_P, targets);
  };
  auto record = [&](const GaitSample& s, const Eigen::VectorXd& q, const ik::IkResult& r) {
    out.t_s.push_back(s.t_s);
    out.q.push_back(q);
    out.stance.push_back(s.stance);
    out.X_WStance.push_back(s.sole(s.stance));
    out.iterations.push_back(r.iterations);
    double p = 0.0, o = 0.0, m = 0.0;
    for (const ik::IkTaskResidual& res : r.residuals) {
      p = std::max(p, res.position_m);
      o = std::max(o, res.orientation_rad);
      m = std::max(m, res.momentum);
    }
    out.max_position_error_m.push_back(p);
    out.max_orientation_error_rad.push_back(o);
    out.momentum_error.push_back(m);
  };
  auto failAt = [&](std::size_t k, const GaitSample& s, const ik::IkResult& r) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "sample %zu (t = %.3f s, %s): ", k, s.t_s, supportPhaseName(s.phase));
    out.success = false;
    out.message = buf + r.message;
  };

  // First sample: from the crouched guess, momentum off.
  const GaitSample& s0 = gait.samples.front();
  {
    KinematicsData kin(model);
    forwardKinematics(model, Eigen::VectorXd::Zero(model.nq()), Pose::Identity(), kin);
    const double zero_cog_m = kin.p_WCog.z() - kin.X_WF[model.legs[0].sole_frame].p.z();
    const double leg_m = (kin.X_WB[model.legs[0].body[0]].p - kin.X_WF[model.legs[0].sole_frame].p).norm();
    const double drop = zero_cog_m - (s0.p_WCog.z() - s0.sole(s0.stance).p.z());
    const double ratio = std::clamp(1.0 - drop / leg_m, 0.3, 0.999);
    Eigen::VectorXd q = ik::crouchGuess(model, 2.0 * std::acos(ratio));
    // Limb offsets from the guess (pelvis at the origin): hand - COG, pelvis axes.
    forwardKinematics(model, q, Pose::Identity(), kin);
    for (int l = 0; l < n_limbs; ++l) {
      const Task& t = tasks.tasks[2 + l];
      limb_offset_P[l] = (t.frame >= 0 ? kin.X_WF[t.frame].p : kin.X_WB[t.body].p) - kin.p_WCog;
    }
    setTargets(s0, nullptr);
    ik::IkOptions first = options_.ik;
    first.max_iterations = std::max(first.max_iterations, options_.initial_max_iterations);
    solver.setOptions(first);
    const ik::IkResult& r = solver.solve(sampleIkRequest(s0, targets, gait.dt_s), q);
    record(s0, q, r);
    if (!r.success()) {
      failAt(0, s0, r);
      return out;
    }
    solver.setOptions(options_.ik);
  }
  out.t_s.reserve(gait.samples.size());
  // Reference of the IK's null-space objective (IkOptions::posture_gain): the first sample's
  // posture, so the redundant joints (waist, arms, neck) come back to it instead of drifting.
  const Eigen::VectorXd q_posture = out.q.back();
  Eigen::VectorXd q = out.q.back(), q_prev = q;
  for (std::size_t k = 1; k < gait.samples.size(); ++k) {
    const GaitSample& s = gait.samples[k];
    setTargets(s, &gait.samples[k - 1]);
    ik::IkRequest req = sampleIkRequest(s, targets, gait.dt_s);
    req.q_prev = &q_prev;
    req.q_posture = &q_posture;
    const ik::IkResult& r = solver.solve(req, q);
    record(s, q, r);
    if (!r.success()) {
      failAt(k, s, r);
      return out;
    }
    q_prev = q;
  }
  return out;
}

}  // namespace walk::gait
