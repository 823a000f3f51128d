#include "walk/control/planned_motion.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "walk/ik/whole_body_ik.hpp"

namespace walk::control {
PlannedMotion::PlannedMotion(const Model& model, const gait::GaitLimits& limits, const TaskSet& tasks,
                             const ik::IkOptions& ik, int n_limbs, int lz_task, PlannedMotionOptions options)
    : model_(model),
      limits_(limits),
      options_(options),
      n_limbs_(n_limbs),
      layout_{n_limbs, 2 + n_limbs, lz_task},
      ik_options_(ik),
      first_options_(ik),
      targets_(tasks.tasks.size()),
      limb_offset_P_(static_cast<std::size_t>(n_limbs), Eigen::Vector3d::Zero()),
      ws_(model) {
  if (options_.window_samples < 4)
    throw std::invalid_argument("PlannedMotion: window_samples must be at least 4, got " +
                                std::to_string(options_.window_samples));
  if (options_.max_iterations < 1 || options_.first_max_iterations < 1)
    throw std::invalid_argument("PlannedMotion: the iteration limits must be at least 1");
  ik_options_.min_iterations = std::min(std::max(1, ik_options_.min_iterations), options_.max_iterations);
  ik_options_.max_iterations = options_.max_iterations;
  first_options_.min_iterations = 0;  // a start posture already on its targets is kept
  first_options_.max_iterations = options_.first_max_iterations;
  ik_ = std::make_unique<ik::WholeBodyIk>(model, tasks, ik_options_);
  ring_ = options_.window_samples;
  const int nq = model.nq();
  q_ring_.resize(nq, ring_);
  tau_ring_.resize(nq, ring_);
  q_.resize(nq);
  q_prev_.resize(nq);
  q_first_.resize(nq);
  qd_.resize(nq);
  qdd_.resize(nq);
}

PlannedMotion::~PlannedMotion() = default;

void PlannedMotion::setPosturePull(double posture_gain, bool moves_momentum) {
  if (ik_options_.posture_gain == posture_gain && ik_options_.posture_moves_momentum == moves_momentum) return;
  for (ik::IkOptions* o : {&ik_options_, &first_options_}) {
    o->posture_gain = posture_gain;
    o->posture_moves_momentum = moves_momentum;
  }
  ik_->setOptions(ik_options_);
}

void PlannedMotion::begin(const gait::GaitTrajectory& gait, const Eigen::VectorXd& q_start,
                          const std::vector<Eigen::Vector3d>& limb_offset_P, const Eigen::VectorXd* q_posture) {
  if (gait.samples.size() < 3)
    throw std::invalid_argument("PlannedMotion::begin: the gait has " + std::to_string(gait.samples.size()) +
                                " samples, need at least 3");
  if (q_start.size() != model_.nq())
    throw std::invalid_argument("PlannedMotion::begin: q_start has " + std::to_string(q_start.size()) +
                                " entries, robot '" + model_.name + "' has " + std::to_string(model_.nq()));
  if (static_cast<int>(limb_offset_P.size()) != n_limbs_)
    throw std::invalid_argument("PlannedMotion::begin: " + std::to_string(limb_offset_P.size()) + " limb offsets for " +
                                std::to_string(n_limbs_) + " limb tasks");
  if (q_posture && q_posture->size() != model_.nq())
    throw std::invalid_argument("PlannedMotion::begin: q_posture has " + std::to_string(q_posture->size()) +
                                " entries, robot '" + model_.name + "' has " + std::to_string(model_.nq()));
  gait_ = &gait;
  n_ = static_cast<int>(gait.samples.size());
  solved_ = -1;
  ready_ = -1;
  failures_ = 0;
  worst_m_ = 0.0;
  failure_text_[0] = '\0';
  limb_offset_P_ = limb_offset_P;
  p_mb_.resize(static_cast<std::size_t>(n_));
  for (int i = 0; i < model_.nq(); ++i) {
    const JointLimits& lim = model_.bodies[Model::bodyOfQ(i)].limits;
    q_(i) = std::clamp(q_start(i), lim.q_min_rad, lim.q_max_rad);
  }
  ik_->resetJointWeightHistory();
  solveSample(0);
  q_first_ = q_posture ? *q_posture : q_;
}

void PlannedMotion::solveSample(int j) {
  const gait::GaitSample& s = gait_->samples[static_cast<std::size_t>(j)];
  const double yaw_rate =
      j > 0 ? gait::headingRate(gait_->samples[static_cast<std::size_t>(j - 1)], s, gait_->dt_s) : 0.0;
  gait::setSampleIkTargets(model_, layout_, s, gait::plannedPlacement(s), yaw_rate, ik_->kinematics(),
                           limb_offset_P_, targets_);
  ik::IkRequest req = gait::sampleIkRequest(s, targets_, gait_->dt_s);
  if (j > 0) {
    q_prev_ = q_;
    req.q_prev = &q_prev_;
    req.q_posture = &q_first_;
  } else {
    ik_->setOptions(first_options_);
  }
  const ik::IkResult& r = ik_->solve(req, q_);
  if (j == 0) ik_->setOptions(ik_options_);
  if (!r.success()) {
    double worst = 0.0;
    for (const ik::IkTaskResidual& res : r.residuals) worst = std::max(worst, res.position_m);
    worst_m_ = std::max(worst_m_, worst);
    if (failures_++ == 0)
      std::snprintf(failure_text_, sizeof failure_text_, "planned motion, sample %d (t = %.3f s, %s): %s", j, s.t_s,
                    gait::supportPhaseName(s.phase), r.message.c_str());
  }
  q_ring_.col(column(j)) = q_;
  solved_ = j;
}

void PlannedMotion::computeTorque(int j) {
  const int a = std::clamp(j, 1, n_ - 2);  // end samples use their neighbours' differences
  const double dt = gait_->dt_s;
  const auto qm = q_ring_.col(column(a - 1)), q0 = q_ring_.col(column(a)), qp = q_ring_.col(column(a + 1));
  qd_ = (qp - qm) / (2.0 * dt);
  qdd_ = (qp - 2.0 * q0 + qm) / (dt * dt);
  plannedTorqueAt(model_, limits_, gait_->samples[static_cast<std::size_t>(j)], q_ring_.col(column(j)), qd_, qdd_, ws_,
                  tau_ring_.col(column(j)), &p_mb_[static_cast<std::size_t>(j)]);
}

int PlannedMotion::advance(int through, int max_new) {
  if (gait_ == nullptr) return 0;
  through = std::min(through, n_ - 1);
  int solves = 0;
  while (ready_ < through && solves < max_new && solved_ < n_ - 1) {
    solveSample(solved_ + 1);
    ++solves;
    // Sample j is ready once the postures of its differences are solved.
    const int ready = solved_ >= n_ - 1 ? n_ - 1 : (solved_ >= 2 ? solved_ - 1 : -1);
    while (ready_ < ready) computeTorque(++ready_);
  }
  return solves;
}

Eigen::Ref<const Eigen::VectorXd> PlannedMotion::torque(int k) const { return tau_ring_.col(column(k)); }

}  // namespace walk::control
