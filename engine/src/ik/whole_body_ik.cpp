#include "walk/ik/whole_body_ik.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <string>

#include "walk/ik/conventional_jacobian.hpp"
#include "walk/ik/joint_limit_weights.hpp"
#include "walk/ik/task_error.hpp"

namespace walk::ik {

const char* ikMethodName(IkMethod m) {
  switch (m) {
    case IkMethod::Rdls: return "RDLS";
    case IkMethod::Wln: return "WLN";
    case IkMethod::Rwln: return "RWLN";
  }
  return "?";
}

const char* jacobianFormName(JacobianForm f) { return f == JacobianForm::FixedFoot ? "F-Jacobian" : "conventional"; }

namespace {

void checkOptions(const IkOptions& o) {
  auto bad = [](const char* field, double v) {
    throw std::invalid_argument(std::string("IkOptions::") + field + " is out of range: " + std::to_string(v));
  };
  if (o.max_iterations < 1) bad("max_iterations", o.max_iterations);
  if (o.min_iterations < 0 || o.min_iterations > o.max_iterations) bad("min_iterations", o.min_iterations);
  if (!(o.position_tolerance_m > 0.0)) bad("position_tolerance_m", o.position_tolerance_m);
  if (!(o.orientation_tolerance_rad > 0.0)) bad("orientation_tolerance_rad", o.orientation_tolerance_rad);
  if (!(o.momentum_tolerance > 0.0)) bad("momentum_tolerance", o.momentum_tolerance);
  if (!(o.damping_max >= 0.0)) bad("damping_max", o.damping_max);
  if (!(o.regularisation >= 0.0)) bad("regularisation", o.regularisation);
  if (!(o.max_joint_weight >= 1.0)) bad("max_joint_weight", o.max_joint_weight);
  if (!(o.limit_margin_rad >= 0.0)) bad("limit_margin_rad", o.limit_margin_rad);
  if (!(o.velocity_limit_fraction >= 0.0)) bad("velocity_limit_fraction", o.velocity_limit_fraction);
  if (!(o.posture_gain >= 0.0 && o.posture_gain <= 1.0)) bad("posture_gain", o.posture_gain);
  if (!(o.wln_direction_blend >= 0.0)) bad("wln_direction_blend", o.wln_direction_blend);
}

bool usesJointWeights(IkMethod m) { return m == IkMethod::Wln || m == IkMethod::Rwln; }
bool usesDamping(IkMethod m) { return m == IkMethod::Rdls || m == IkMethod::Rwln; }

}  // namespace

WholeBodyIk::WholeBodyIk(const Model& model, TaskSet tasks, IkOptions options)
    : model_(&model),
      tasks_(std::move(tasks)),
      options_(options),
      nq_(model.nq()),
      m_(tasks_.rows()),
      kin_(model),
      ws_(model),
      J_(m_, nq_),
      J_floating_(m_, nq_ + 6),
      Jw_(m_, nq_),
      A_(m_, m_),
      llt_(m_),
      A_free_(m_, m_),
      llt_free_(m_),
      row_scale_(m_),
      e_(m_),
      y_(m_),
      dq_(nq_),
      dq_sample_(nq_),
      sqrt_winv_(nq_),
      w_(nq_),
      abs_dH_(nq_),
      abs_dH_prev_(Eigen::VectorXd::Zero(nq_)),
      q_try_(nq_),
      velocity_box_(Eigen::VectorXd::Constant(nq_, std::numeric_limits<double>::infinity())),
      q_mid_(nq_),
      u_null_(nq_),
      y_null_(m_),
      row_active_(m_, 1),
      momentum_row_(m_, 0) {
  for (int i = 0; i < nq_; ++i) {
    const JointLimits& lim = model.bodies[Model::bodyOfQ(i)].limits;
    const bool bounded = std::isfinite(lim.q_min_rad) && std::isfinite(lim.q_max_rad);
    q_mid_(i) = bounded ? 0.5 * (lim.q_min_rad + lim.q_max_rad) : 0.0;  // unbounded (continuous): its zero
  }
  if (!model.hasLegs()) throw std::invalid_argument("WholeBodyIk: robot '" + model.name + "' has no legs");
  if (tasks_.tasks.empty()) throw std::invalid_argument("WholeBodyIk: the task set is empty");
  validateTaskSet(model, tasks_);
  setOptions(options);
  taskRowWeights(tasks_, row_scale_);
  row_scale_ = row_scale_.cwiseSqrt();
  int row = 0;
  for (const Task& t : tasks_.tasks) {
    task_row_.push_back(row);
    for (int r = 0; r < taskRows(t.kind); ++r) momentum_row_[static_cast<std::size_t>(row + r)] = isMomentumTask(t.kind) ? 1 : 0;
    row += taskRows(t.kind);
  }
  result_.residuals.resize(tasks_.tasks.size());
  result_.message.reserve(256);
}

void WholeBodyIk::setOptions(const IkOptions& options) {
  checkOptions(options);
  if (options.posture_weights.size() != 0 && options.posture_weights.size() != nq_)
    throw std::invalid_argument("IkOptions::posture_weights has " + std::to_string(options.posture_weights.size()) +
                                " entries, the model has " + std::to_string(nq_) + " joints");
  for (Eigen::Index i = 0; i < options.posture_weights.size(); ++i)
    if (!(options.posture_weights(i) >= 0.0))
      throw std::invalid_argument("IkOptions::posture_weights(" + std::to_string(i) + ") = " +
                                  std::to_string(options.posture_weights(i)) + " (must be >= 0)");
  for (const int i : options.locked_joints)
    if (i < 0 || i >= nq_)
      throw std::invalid_argument("IkOptions::locked_joints: joint index " + std::to_string(i) + " is outside [0, " +
                                  std::to_string(nq_) + ")");
  if (options.form == JacobianForm::Conventional)
    for (size_t t = 0; t < tasks_.tasks.size(); ++t)
      if (isMomentumTask(tasks_.tasks[t].kind))
        throw std::invalid_argument("WholeBodyIk: task " + std::to_string(t) + " ('" + tasks_.tasks[t].label +
                                    "') is a momentum task; the conventional Jacobian (3-1) has none");
  options_ = options;
}

int WholeBodyIk::taskIndex(std::string_view label) const {
  for (size_t t = 0; t < tasks_.tasks.size(); ++t)
    if (tasks_.tasks[t].label == label) return static_cast<int>(t);
  return -1;
}

void WholeBodyIk::evaluate(const IkRequest& request, const Eigen::Ref<const Eigen::VectorXd>& q, bool momentum_on) {
  const Model& model = *model_;
  forwardKinematicsFixedFoot(model, q, stance_, request.X_WS, kin_);
  if (options_.form == JacobianForm::FixedFoot)
    assembleGlobalJacobian(model, kin_, JacobianRoot::fixedFoot(stance_), tasks_, ws_, J_);
  else
    assembleConventionalJacobian(model, kin_, stance_, tasks_, ws_, J_floating_, J_);
  for (size_t t = 0; t < tasks_.tasks.size(); ++t) {
    const Task& task = tasks_.tasks[t];
    const int row = task_row_[t], k = taskRows(task.kind);
    IkTaskResidual& r = result_.residuals[t];
    const bool active = momentum_on || !isMomentumTask(task.kind);
    r.active = active;
    for (int i = 0; i < k; ++i) row_active_[row + i] = active ? 1 : 0;
    if (!active) {
      J_.middleRows(row, k).setZero();
      e_.segment(row, k).setZero();
      r.position_m = r.orientation_rad = r.momentum = 0.0;
      continue;
    }
    taskError(model, kin_, stance_, options_.form, task, request.targets[t], J_.middleRows(row, k), dq_sample_,
              dt_s_, e_.segment(row, k), r);
  }
}

bool WholeBodyIk::allSatisfied() {
  bool all = true;
  for (size_t t = 0; t < tasks_.tasks.size(); ++t) {
    IkTaskResidual& r = result_.residuals[t];
    r.satisfied = !r.active || (r.position_m <= options_.position_tolerance_m &&
                                r.orientation_rad <= options_.orientation_tolerance_rad &&
                                r.momentum <= options_.momentum_tolerance);
    all = all && r.satisfied;
  }
  return all;
}

void WholeBodyIk::solveStep(const Eigen::Ref<const Eigen::VectorXd>& q) {
  // J~ = S J W^-1/2, A = J~ J~^T (rows x rows).
  Jw_.noalias() = row_scale_.asDiagonal() * J_ * sqrt_winv_.asDiagonal();
  A_.noalias() = Jw_ * Jw_.transpose();
  double max_diag = 0.0;
  for (int r = 0; r < m_; ++r) max_diag = std::max(max_diag, A_(r, r));
  if (!(max_diag > 0.0)) max_diag = 1.0;
  const double reg = options_.regularisation * max_diag;
  // A row with no joint to move it (switched off, or every joint of it frozen) is decoupled.
  const double empty_row = 1e-14 * max_diag;
  for (int r = 0; r < m_; ++r) {
    if (A_(r, r) <= empty_row) {
      A_.row(r).setZero();
      A_.col(r).setZero();
      A_(r, r) = max_diag;
      row_active_[r] = 0;
    } else {
      A_(r, r) += reg;
    }
  }
  llt_.compute(A_);
  double log_h = 0.0;
  bool ok = llt_.info() == Eigen::Success;
  if (ok) {
    const auto& L = llt_.matrixLLT();
    for (int r = 0; r < m_; ++r)
      if (row_active_[r]) log_h += std::log(L(r, r));
  }
  result_.manipulability = ok ? std::exp(log_h) : 0.0;
  result_.damping = 0.0;
  const double h_s = options_.manipulability_threshold;
  double a = 0.0;
  if (usesDamping(options_.method) && h_s > 0.0 && result_.manipulability < h_s)
    a = options_.damping_max * (1.0 - result_.manipulability / h_s);  // (2-12)
  if (!ok && a == 0.0) a = std::max(options_.damping_max, 1e-10 * max_diag);
  if (a > 0.0) {
    for (int r = 0; r < m_; ++r)
      if (row_active_[r]) A_(r, r) += a;
    llt_.compute(A_);
    result_.damping = a;
  }
  y_ = row_scale_.cwiseProduct(e_);
  for (int r = 0; r < m_; ++r)
    if (!row_active_[r]) y_(r) = 0.0;
  llt_.solveInPlace(y_);
  dq_.noalias() = Jw_.transpose() * y_;
  if (options_.posture_gain > 0.0) {
    // Null-space objective: u = k W^-1/2 (q_ref - q), dq_N = W^-1/2 (u - J~^T A^-1 J~ u).
    const Eigen::VectorXd& q_ref = q_posture_ ? *q_posture_ : q_mid_;
    u_null_ = options_.posture_gain * sqrt_winv_.cwiseProduct(q_ref - q);
    if (options_.posture_weights.size() == nq_) u_null_.array() *= options_.posture_weights.array();
    y_null_.noalias() = Jw_ * u_null_;
    for (int r = 0; r < m_; ++r)
      if (!row_active_[r]) y_null_(r) = 0.0;
    if (options_.posture_moves_momentum) {
      // Projected on the null space of the other tasks only: the momentum rows decoupled.
      A_free_ = A_;
      for (int r = 0; r < m_; ++r)
        if (momentum_row_[static_cast<std::size_t>(r)]) {
          A_free_.row(r).setZero();
          A_free_.col(r).setZero();
          A_free_(r, r) = 1.0;
          y_null_(r) = 0.0;
        }
      llt_free_.compute(A_free_);
      llt_free_.solveInPlace(y_null_);
    } else {
      llt_.solveInPlace(y_null_);
    }
    u_null_.noalias() -= Jw_.transpose() * y_null_;
    dq_ += u_null_;
  }
  dq_.array() *= sqrt_winv_.array();
}

void WholeBodyIk::fail(IkStatus status, const char* what) {
  result_.status = status;
  result_.message = what;
}

bool WholeBodyIk::reportLimitViolation(const Eigen::Ref<const Eigen::VectorXd>& q, const char* when) {
  for (int i = 0; i < nq_; ++i) {
    const JointLimits& lim = model_->bodies[Model::bodyOfQ(i)].limits;
    if (q(i) >= lim.q_min_rad && q(i) <= lim.q_max_rad) continue;
    result_.status = IkStatus::JointLimitViolation;
    result_.violating_joint = i;
    result_.violating_value_rad = q(i);
    result_.message = std::string(when) + "joint " + model_->bodies[Model::bodyOfQ(i)].joint_name + " = " +
                      std::to_string(q(i)) + " rad is outside its limits [" + std::to_string(lim.q_min_rad) + ", " +
                      std::to_string(lim.q_max_rad) + "]";
    return true;
  }
  return false;
}

const IkResult& WholeBodyIk::solve(const IkRequest& request, Eigen::Ref<Eigen::VectorXd> q) {
  const Model& model = *model_;
  if (q.size() != nq_)
    throw std::invalid_argument("WholeBodyIk::solve: q has " + std::to_string(q.size()) + " entries, robot '" +
                                model.name + "' has " + std::to_string(nq_) + " joints");
  if (request.targets.size() != tasks_.tasks.size())
    throw std::invalid_argument("WholeBodyIk::solve: " + std::to_string(request.targets.size()) +
                                " targets for " + std::to_string(tasks_.tasks.size()) + " tasks");
  if (request.q_prev && request.q_prev->size() != nq_)
    throw std::invalid_argument("WholeBodyIk::solve: q_prev has " + std::to_string(request.q_prev->size()) +
                                " entries, expected " + std::to_string(nq_));
  if (request.q_posture && request.q_posture->size() != nq_)
    throw std::invalid_argument("WholeBodyIk::solve: q_posture has " + std::to_string(request.q_posture->size()) +
                                " entries, expected " + std::to_string(nq_));
  if (request.q_posture && !request.q_posture->allFinite())
    throw std::invalid_argument("WholeBodyIk::solve: q_posture is not finite");
  if (!(request.dt_s > 0.0))
    throw std::invalid_argument("WholeBodyIk::solve: dt_s must be positive, got " + std::to_string(request.dt_s));
  for (int i = 0; i < nq_; ++i)
    if (!std::isfinite(q(i)))
      throw std::invalid_argument("WholeBodyIk::solve: q[" + std::to_string(i) + "] (" +
                                  model.bodies[Model::bodyOfQ(i)].joint_name + ") is not finite");
  for (size_t t = 0; t < tasks_.tasks.size(); ++t) {
    const IkTaskTarget& g = request.targets[t];
    if (!g.p_W.allFinite() || !g.R_W.allFinite() || !g.R_RF.allFinite() || !g.momentum_W.allFinite())
      throw std::invalid_argument("WholeBodyIk::solve: target of task " + std::to_string(t) + " ('" +
                                  tasks_.tasks[t].label + "') is not finite");
  }
  stance_ = request.stance;
  dt_s_ = request.dt_s;
  q_posture_ = request.q_posture;
  const bool momentum_on = request.q_prev != nullptr;
  if (momentum_on) dq_sample_ = q - *request.q_prev;
  else dq_sample_.setZero();
  // Velocity guard: |q - q_prev| <= fraction x velocity limit x dt_s (only with q_prev).
  const bool velocity_guard = momentum_on && options_.velocity_limit_fraction > 0.0;
  for (int i = 0; i < nq_; ++i) {
    const double v = model.bodies[Model::bodyOfQ(i)].limits.velocity_max_rad_s;
    velocity_box_(i) = velocity_guard && v > 0.0 && !velocityLooksLikePlaceholder(v)
                           ? options_.velocity_limit_fraction * v * dt_s_
                           : std::numeric_limits<double>::infinity();
  }

  result_.status = IkStatus::NotConverged;
  result_.iterations = 0;
  result_.failed_task = -1;
  result_.violating_joint = -1;
  result_.frozen_joints = 0;
  result_.velocity_limited_joint = -1;
  result_.message.clear();

  // The start must be inside the limits (on a limit is allowed: the guard keeps it from leaving).
  if (reportLimitViolation(q, "start posture: ")) return result_;

  const bool weighted = usesJointWeights(options_.method);
  for (int it = 0;; ++it) {
    evaluate(request, q, momentum_on);
    if (allSatisfied() && it >= options_.min_iterations) {
      result_.status = IkStatus::Converged;
      break;
    }
    if (it == options_.max_iterations) break;
    // Joint weights (2-13..2-16).
    if (weighted) {
      jointLimitGradientAbs(model, q, options_.max_joint_weight, abs_dH_);
      if (options_.wln_direction_rule) blendedChanDubeyWeights(abs_dH_, abs_dH_prev_, options_.wln_direction_blend, w_);
      else w_ = abs_dH_.array() + 1.0;
      abs_dH_prev_ = abs_dH_;
      sqrt_winv_ = w_.cwiseInverse().cwiseSqrt();
    } else {
      sqrt_winv_.setOnes();
    }
    for (const int i : options_.locked_joints) sqrt_winv_(i) = 0.0;
    // Step with the interior guard: freeze any joint whose step would leave the interior.
    double alpha = 1.0;
    for (int pass = 0;; ++pass) {
      solveStep(q);
      int frozen_now = 0;
      for (int i = 0; i < nq_; ++i) {
        const JointLimits& lim = model.bodies[Model::bodyOfQ(i)].limits;
        const double qn = q(i) + dq_(i);
        const double lo = lim.q_min_rad + options_.limit_margin_rad, hi = lim.q_max_rad - options_.limit_margin_rad;
        if (sqrt_winv_(i) > 0.0 && ((qn < lo && dq_(i) < 0.0) || (qn > hi && dq_(i) > 0.0))) {
          sqrt_winv_(i) = 0.0;
          ++frozen_now;
        }
        const double dn = dq_sample_(i) + dq_(i), box = velocity_box_(i);
        if (sqrt_winv_(i) > 0.0 && ((dn < -box && dq_(i) < 0.0) || (dn > box && dq_(i) > 0.0))) {
          sqrt_winv_(i) = 0.0;
          result_.velocity_limited_joint = i;
          ++frozen_now;
        }
      }
      result_.frozen_joints += frozen_now;
      if (frozen_now == 0) break;
      if (pass == 8) {
        // Still leaving after repeated freezing: shorten the whole step so it stays inside.
        for (int i = 0; i < nq_; ++i) {
          const JointLimits& lim = model.bodies[Model::bodyOfQ(i)].limits;
          const double lo = lim.q_min_rad + options_.limit_margin_rad, hi = lim.q_max_rad - options_.limit_margin_rad;
          if (dq_(i) < 0.0 && q(i) + dq_(i) < lo) alpha = std::min(alpha, std::max(0.0, (lo - q(i)) / dq_(i)));
          if (dq_(i) > 0.0 && q(i) + dq_(i) > hi) alpha = std::min(alpha, std::max(0.0, (hi - q(i)) / dq_(i)));
          const double box = velocity_box_(i);
          if (dq_(i) < 0.0 && dq_sample_(i) + dq_(i) < -box)
            alpha = std::min(alpha, std::max(0.0, (-box - dq_sample_(i)) / dq_(i)));
          if (dq_(i) > 0.0 && dq_sample_(i) + dq_(i) > box)
            alpha = std::min(alpha, std::max(0.0, (box - dq_sample_(i)) / dq_(i)));
        }
        break;
      }
    }
    q += alpha * dq_;
    dq_sample_ += alpha * dq_;
    result_.iterations = it + 1;
  }

  // Final guard: report, never hide, a joint outside its limits.
  if (reportLimitViolation(q, "")) return result_;
  if (result_.status == IkStatus::Converged) return result_;

  // Name the task farthest outside its tolerance.
  double worst = -1.0;
  for (size_t t = 0; t < tasks_.tasks.size(); ++t) {
    const IkTaskResidual& r = result_.residuals[t];
    if (r.satisfied) continue;
    const double ratio = std::max({r.position_m / options_.position_tolerance_m,
                                   r.orientation_rad / options_.orientation_tolerance_rad,
                                   r.momentum / options_.momentum_tolerance});
    if (ratio > worst) worst = ratio, result_.failed_task = static_cast<int>(t);
  }
  const IkTaskResidual& r = result_.residuals[result_.failed_task];
  const Task& task = tasks_.tasks[result_.failed_task];
  char buf[256];
  const std::string label = task.label.empty() ? "task " + std::to_string(result_.failed_task) : task.label;
  if (r.position_m / options_.position_tolerance_m >= r.orientation_rad / options_.orientation_tolerance_rad &&
      r.position_m > options_.position_tolerance_m)
    std::snprintf(buf, sizeof buf, "%s: %.3g mm from target after %d iterations (tolerance %.3g mm)", label.c_str(),
                  r.position_m * 1e3, result_.iterations, options_.position_tolerance_m * 1e3);
  else if (r.orientation_rad > options_.orientation_tolerance_rad)
    std::snprintf(buf, sizeof buf, "%s: %.3g deg from target after %d iterations (tolerance %.3g deg)",
                  label.c_str(), r.orientation_rad * 180.0 / M_PI, result_.iterations,
                  options_.orientation_tolerance_rad * 180.0 / M_PI);
  else
    std::snprintf(buf, sizeof buf, "%s: %.3g from target after %d iterations (tolerance %.3g, kg m/s or kg m^2/s)",
                  label.c_str(), r.momentum, result_.iterations, options_.momentum_tolerance);
  fail(IkStatus::NotConverged, buf);
  // Where it is stuck: the stance side, the joint the velocity guard held and the joints within
  // 0.02 rad of a limit.
  result_.message += std::string("; stance ") + sideName(stance_);
  if (result_.velocity_limited_joint >= 0) {
    const Body& b = model.bodies[Model::bodyOfQ(result_.velocity_limited_joint)];
    std::snprintf(buf, sizeof buf, "; joint %s held at its velocity limit %.2f rad/s", b.joint_name.c_str(),
                  b.limits.velocity_max_rad_s);
    result_.message += buf;
  }
  bool any = false;
  for (int i = 0; i < nq_; ++i) {
    const Body& b = model.bodies[Model::bodyOfQ(i)];
    const double lo = q(i) - b.limits.q_min_rad, hi = b.limits.q_max_rad - q(i);
    if (std::min(lo, hi) >= 0.02) continue;
    std::snprintf(buf, sizeof buf, "%s %s = %.3f rad (limit %.3f)", any ? "," : "; joints at a limit:",
                  b.joint_name.c_str(), q(i), lo < hi ? b.limits.q_min_rad : b.limits.q_max_rad);
    result_.message += buf;
    any = true;
  }
  return result_;
}

double WholeBodyIk::manipulability(const Eigen::Ref<const Eigen::VectorXd>& q, Side stance, const Pose& X_WS) {
  std::vector<IkTaskTarget> targets(tasks_.tasks.size());
  IkRequest req;
  req.stance = stance;
  req.X_WS = X_WS;
  req.targets = targets;
  stance_ = stance;
  dq_sample_.setZero();
  evaluate(req, q, false);
  sqrt_winv_.setOnes();
  const IkOptions saved = options_;
  options_.method = IkMethod::Wln;  // no damping for the measurement
  options_.posture_gain = 0.0;
  q_posture_ = nullptr;
  solveStep(q);
  options_ = saved;
  return result_.manipulability;
}

}  // namespace walk::ik
