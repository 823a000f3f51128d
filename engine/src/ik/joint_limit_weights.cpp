#include "walk/ik/joint_limit_weights.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace walk::ik {

double jointLimitCriterion(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q) {
  double H = 0.0;
  for (int i = 0; i < model.nq(); ++i) {
    const JointLimits& lim = model.bodies[Model::bodyOfQ(i)].limits;
    if (!std::isfinite(lim.q_min_rad) || !std::isfinite(lim.q_max_rad)) {
      H += 1.0;  // an unbounded (continuous) joint: the criterion's limit for an infinite range
      continue;
    }
    const double up = lim.q_max_rad - q(i), lo = q(i) - lim.q_min_rad;
    if (!(up > 0.0 && lo > 0.0)) return std::numeric_limits<double>::infinity();
    const double range = lim.q_max_rad - lim.q_min_rad;
    H += range * range / (4.0 * up * lo);
  }
  return H;
}

void jointLimitGradientAbs(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, double max_abs_gradient,
                           Eigen::Ref<Eigen::VectorXd> abs_dH) {
  for (int i = 0; i < model.nq(); ++i) {
    const JointLimits& lim = model.bodies[Model::bodyOfQ(i)].limits;
    if (!std::isfinite(lim.q_min_rad) || !std::isfinite(lim.q_max_rad)) {
      abs_dH(i) = 0.0;  // unbounded: no limit to keep away from
      continue;
    }
    const double up = lim.q_max_rad - q(i), lo = q(i) - lim.q_min_rad;
    if (!(up > 0.0 && lo > 0.0)) {
      abs_dH(i) = max_abs_gradient;
      continue;
    }
    const double range = lim.q_max_rad - lim.q_min_rad;
    const double g = range * range * std::abs(2.0 * q(i) - lim.q_max_rad - lim.q_min_rad) / (4.0 * up * up * lo * lo);
    abs_dH(i) = std::min(g, max_abs_gradient);
  }
}

void chanDubeyWeights(const Eigen::Ref<const Eigen::VectorXd>& abs_dH, const Eigen::Ref<const Eigen::VectorXd>& abs_dH_prev,
                      Eigen::Ref<Eigen::VectorXd> w) {
  for (Eigen::Index i = 0; i < w.size(); ++i) w(i) = abs_dH(i) > abs_dH_prev(i) ? 1.0 + abs_dH(i) : 1.0;
}

void blendedChanDubeyWeights(const Eigen::Ref<const Eigen::VectorXd>& abs_dH, const Eigen::Ref<const Eigen::VectorXd>& abs_dH_prev,
                             double blend, Eigen::Ref<Eigen::VectorXd> w) {
  if (!(blend > 0.0)) {
    chanDubeyWeights(abs_dH, abs_dH_prev, w);
    return;
  }
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (abs_dH(i) <= 0.0) {
      w(i) = 1.0;
      continue;
    }
    const double r = (abs_dH(i) - abs_dH_prev(i)) / (blend * abs_dH(i));
    const double x = std::clamp(0.5 * (r + 1.0), 0.0, 1.0);
    w(i) = 1.0 + abs_dH(i) * x * x * (3.0 - 2.0 * x);
  }
}

}  // namespace walk::ik
