// Square Newton IK of the legs (see leg_ik.hpp).
#include "walk/cog_opt/leg_ik.hpp"

#include <cmath>
#include <cstdio>

#include "walk/ik/task_error.hpp"

namespace walk::cog_opt {

namespace {

TaskSet legTasks() {
  TaskSet t;
  t.tasks.push_back({TaskKind::ChainOrientation, kStanceSoleFrame, -1, 1.0, "stance foot orientation"});
  t.tasks.push_back({TaskKind::FramePose, kSwingSoleFrame, -1, 1.0, "swing foot pose"});
  t.tasks.push_back({TaskKind::Cog, -1, -1, 1.0, "COG"});
  return t;
}

}  // namespace

LegIk::LegIk(const Model& model)
    : model_(&model), tasks_(legTasks()), kin_(model), ws_(model), J_(kLegDofs, model.nq()), e_(kLegDofs),
      dq_sample_(Eigen::VectorXd::Zero(model.nq())) {
  if (!model.hasLegs()) throw std::invalid_argument("LegIk: robot '" + model.name + "' has no legs");
  validateTaskSet(model, tasks_);
  for (int s = 0; s < 2; ++s)
    for (int j = 0; j < 6; ++j) leg_q_[static_cast<std::size_t>(6 * s + j)] = Model::qIndex(model.legs[s].body[j]);
  message_.reserve(256);
}

void LegIk::evaluate(Side stance, const Pose& X_WS, const LegIkTargets& g, const Eigen::Ref<const Eigen::VectorXd>& q) {
  const Model& model = *model_;
  forwardKinematicsFixedFoot(model, q, stance, X_WS, kin_);
  assembleGlobalJacobian(model, kin_, JacobianRoot::fixedFoot(stance), tasks_, ws_, J_);
  targets_[0].R_RF = g.R_PelvisStanceSole;
  targets_[1].p_W = g.X_WSwingSole.p;
  targets_[1].R_W = g.X_WSwingSole.R;
  targets_[2].p_W = g.p_WCog;
  int row = 0;
  ik::IkTaskResidual res;
  for (std::size_t t = 0; t < 3; ++t) {
    const int k = taskRows(tasks_.tasks[t].kind);
    ik::taskError(model, kin_, stance, ik::JacobianForm::FixedFoot, tasks_.tasks[t], targets_[t], J_.middleRows(row, k),
                  dq_sample_, 0.005, e_.segment(row, k), res);
    row += k;
  }
  for (int c = 0; c < kLegDofs; ++c) J_legs_.col(c) = J_.col(leg_q_[static_cast<std::size_t>(c)]);
  e_legs_ = e_;
  lu_.compute(J_legs_);
}

bool LegIk::solve(Side stance, const Pose& X_WS, const LegIkTargets& targets, Eigen::Ref<Eigen::VectorXd> q,
                  int max_iterations, double tolerance, double max_step_rad) {
  const Model& model = *model_;
  message_.clear();
  for (iterations_ = 0;; ++iterations_) {
    evaluate(stance, X_WS, targets, q);
    const double err = e_legs_.cwiseAbs().maxCoeff();
    if (!std::isfinite(err)) {
      message_ = "task error is not finite";
      return false;
    }
    if (err <= tolerance) break;
    if (iterations_ == max_iterations) {
      char buf[160];
      std::snprintf(buf, sizeof buf, "leg IK did not converge: task error %.3g after %d Newton steps", err, iterations_);
      message_ = buf;
      return false;
    }
    if (!(std::abs(lu_.determinant()) > 1e-14)) {
      message_ = "leg Jacobian is singular (a straight knee?)";
      return false;
    }
    LegVector dq = lu_.solve(e_legs_);
    const double big = dq.cwiseAbs().maxCoeff();
    if (big > max_step_rad) dq *= max_step_rad / big;
    for (int c = 0; c < kLegDofs; ++c) q(leg_q_[static_cast<std::size_t>(c)]) += dq(c);
  }
  for (int c = 0; c < kLegDofs; ++c) {
    const int i = leg_q_[static_cast<std::size_t>(c)];
    const JointLimits& lim = model.bodies[Model::bodyOfQ(i)].limits;
    if (!(q(i) > lim.q_min_rad && q(i) < lim.q_max_rad)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "joint %s = %.4f rad is outside its limits [%.4f, %.4f]",
                    model.bodies[Model::bodyOfQ(i)].joint_name.c_str(), q(i), lim.q_min_rad, lim.q_max_rad);
      message_ = buf;
      return false;
    }
  }
  return true;
}

}  // namespace walk::cog_opt
