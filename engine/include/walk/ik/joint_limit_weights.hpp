#pragma once
// The joint-limit performance criterion and the weights of the weighted least-norm (WLN) solution
// of Chan & Dubey (section 2.3, NOTES.md):
//
//   H(q)      = sum_i (q_max,i - q_min,i)^2 / (4 (q_max,i - q_i)(q_i - q_min,i))
//   dH/dq_i   = (q_max - q_min)^2 (2 q_i - q_max - q_min) / (4 (q_max - q_i)^2 (q_i - q_min)^2)
//   w_i       = 1 + |dH/dq_i|   while |dH/dq_i| grows (the joint moves toward a limit),
//               1               otherwise,
//   dq        = W^-1/2 (J W^-1/2)^+ dx.
//
// H's gradient is infinite at a limit; |dH/dq_i| is capped (a large but finite weight) and a
// posture on or outside a limit gets the cap.
#include <Eigen/Core>

#include "walk/model/model.hpp"

namespace walk::ik {

// H(q); +inf when a joint is on or outside a limit.
double jointLimitCriterion(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q);

// |dH/dq_i| for every joint, capped at max_abs_gradient. No allocation.
void jointLimitGradientAbs(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, double max_abs_gradient,
                           Eigen::Ref<Eigen::VectorXd> abs_dH);

// The Chan & Dubey weights from |dH/dq| now and at the previous iterate: w_i = 1 + |dH_i| when
// abs_dH_i > abs_dH_prev_i (moving toward a limit), else 1.
void chanDubeyWeights(const Eigen::Ref<const Eigen::VectorXd>& abs_dH, const Eigen::Ref<const Eigen::VectorXd>& abs_dH_prev,
                      Eigen::Ref<Eigen::VectorXd> w);

// The direction rule blended over a relative change: with r_i = (abs_dH_i - abs_dH_prev_i) /
// (blend abs_dH_i), w_i = 1 + |dH_i| b(r_i), b rising smoothly (cubic) from 0 at r <= -1 (moving
// away from the limit) to 1 at r >= 1 (toward it), 1/2 at the turning point. The weights then
// change continuously along a smooth joint trajectory instead of jumping by |dH_i| where a joint
// turns back from a limit. blend <= 0: chanDubeyWeights. No allocation.
void blendedChanDubeyWeights(const Eigen::Ref<const Eigen::VectorXd>& abs_dH, const Eigen::Ref<const Eigen::VectorXd>& abs_dH_prev,
                             double blend, Eigen::Ref<Eigen::VectorXd> w);

}  // namespace walk::ik
