// ZMP reference from segments joined by 9th-degree polynomials (section 7.3).
#include "walk/lqsi/zmp_reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace walk::lqsi {

double smoothStep9(double tau) {
  const double t = std::clamp(tau, 0.0, 1.0);
  const double t5 = t * t * t * t * t;
  return t5 * (126.0 + t * (-420.0 + t * (540.0 + t * (-315.0 + t * 70.0))));
}

double smoothStep9Derivative(double tau) {
  if (tau <= 0.0 || tau >= 1.0) return 0.0;
  const double t = tau;
  const double t4 = t * t * t * t;
  return t4 * (630.0 + t * (-2520.0 + t * (3780.0 + t * (-2520.0 + t * 630.0))));
}

double smoothStep9SecondDerivative(double tau) {
  if (tau <= 0.0 || tau >= 1.0) return 0.0;
  const double t = tau;
  const double t3 = t * t * t;
  return t3 * (2520.0 + t * (-12600.0 + t * (22680.0 + t * (-17640.0 + t * 5040.0))));
}

ZmpReference::ZmpReference(const Eigen::Vector3d& p_W_start)
    : start_point_(p_W_start), end_point_(p_W_start) {
  if (!p_W_start.allFinite()) throw std::invalid_argument("ZmpReference: start point not finite");
}

ZmpReference& ZmpReference::hold(double duration_s) {
  if (!(duration_s >= 0.0) || !std::isfinite(duration_s)) {
    throw std::invalid_argument("ZmpReference::hold: duration_s = " + std::to_string(duration_s) +
                                " must be finite and >= 0");
  }
  if (duration_s > 0.0) {
    segments_.push_back({end_time_s_, duration_s, end_point_, end_point_});
    end_time_s_ += duration_s;
  }
  return *this;
}

ZmpReference& ZmpReference::moveTo(const Eigen::Vector3d& p_W, double duration_s) {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) {
    throw std::invalid_argument("ZmpReference::moveTo: duration_s = " +
                                std::to_string(duration_s) + " must be finite and > 0");
  }
  if (!p_W.allFinite()) throw std::invalid_argument("ZmpReference::moveTo: target not finite");
  segments_.push_back({end_time_s_, duration_s, end_point_, p_W});
  end_time_s_ += duration_s;
  end_point_ = p_W;
  return *this;
}

const ZmpReference::Segment* ZmpReference::find(double t_s) const {
  if (segments_.empty() || t_s < segments_.front().t0_s) return nullptr;
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t_s,
                             [](double t, const Segment& s) { return t < s.t0_s; });
  return &*(it - 1);
}

Eigen::Vector3d ZmpReference::position(double t_s) const {
  if (segments_.empty() || t_s <= 0.0) return start_point_;
  if (t_s >= end_time_s_) return end_point_;
  const Segment* s = find(t_s);
  const double tau = (t_s - s->t0_s) / s->duration_s;
  return s->p0_W + (s->p1_W - s->p0_W) * smoothStep9(tau);
}

Eigen::Vector3d ZmpReference::velocity(double t_s) const {
  if (segments_.empty() || t_s <= 0.0 || t_s >= end_time_s_) return Eigen::Vector3d::Zero();
  const Segment* s = find(t_s);
  const double tau = (t_s - s->t0_s) / s->duration_s;
  return (s->p1_W - s->p0_W) * (smoothStep9Derivative(tau) / s->duration_s);
}

}  // namespace walk::lqsi
