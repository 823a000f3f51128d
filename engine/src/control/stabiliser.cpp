#include "walk/control/stabiliser.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "walk/control/planned_torques.hpp"

namespace walk::control {

StabiliserParams closedLoopStabiliserParams() {
  StabiliserParams p;
  p.max_zmp_offset_m = -1.0;
  p.support_margin_m = -1.0;
  p.force_difference_time_s = 0.015;
  p.max_foot_height_correction_m = -1.0;
  return p;
}

StabiliserParams resolvedStabiliserParams(StabiliserParams p, const gait::GaitLimits& limits) {
  if (p.max_zmp_offset_m < 0.0) p.max_zmp_offset_m = 0.25 * limits.footLength();
  if (p.support_margin_m < 0.0) p.support_margin_m = 0.1 * limits.footWidth();
  if (p.max_foot_height_correction_m < 0.0) p.max_foot_height_correction_m = 0.02 * limits.leg_length_m;
  return p;
}

Stabiliser::Stabiliser(const gait::GaitLimits& limits, const StabiliserParams& params, double period_s,
                       double weight_N, double leg_length_m, double kp_ankle_pitch, double kp_ankle_roll)
    : limits_(limits), params_(params), T_(period_s), weight_N_(weight_N), kp_pitch_(kp_ankle_pitch),
      kp_roll_(kp_ankle_roll) {
  if (!(period_s > 0.0) || !(weight_N > 0.0) || !(leg_length_m > 0.0) || !(kp_ankle_pitch > 0.0) ||
      !(kp_ankle_roll > 0.0))
    throw std::invalid_argument("Stabiliser: period, weight, leg length and ankle gains must be positive");
  if (!(params.ankle_damping_time_s > 0.0) || !(params.ankle_return_time_s > 0.0) ||
      !(params.force_difference_time_s > 0.0) || !(params.force_return_time_s > 0.0))
    throw std::invalid_argument("Stabiliser: the damping and return times must be positive");
  K_force_ = weight_N / (0.05 * leg_length_m);
  force_alpha_ = params.force_filter_cutoff_hz > 0.0
                     ? period_s / (1.0 / (2.0 * M_PI * params.force_filter_cutoff_hz) + period_s)
                     : 1.0;
}

void Stabiliser::setAnkleStiffness(double kp_ankle_pitch, double kp_ankle_roll) {
  if (!(kp_ankle_pitch > 0.0) || !(kp_ankle_roll > 0.0))
    throw std::invalid_argument("Stabiliser: ankle stiffness must be positive, got pitch " + std::to_string(kp_ankle_pitch) +
                                ", roll " + std::to_string(kp_ankle_roll) + " N m/rad");
  kp_pitch_ = kp_ankle_pitch;
  kp_roll_ = kp_ankle_roll;
}

void Stabiliser::setForceStiffness(double K_N_per_m) {
  if (!(K_N_per_m > 0.0))
    throw std::invalid_argument("Stabiliser: force difference stiffness must be positive, got " +
                                std::to_string(K_N_per_m) + " N/m");
  K_force_ = K_N_per_m;
}

void Stabiliser::reset() {
  phi_[0].setZero();
  phi_[1].setZero();
  dz_ = 0.0;
  have_forces_ = false;
}

Eigen::Vector3d Stabiliser::desiredZmp(const Eigen::Vector3d& p_WZmpModel, const Eigen::Vector2d& dcm_est,
                                       const Eigen::Vector2d& dcm_model, double omega) const {
  Eigen::Vector2d off = (1.0 + params_.dcm_gain / omega) * (dcm_est - dcm_model);
  const double n = off.norm();
  if (n > params_.max_zmp_offset_m) off *= params_.max_zmp_offset_m / n;
  Eigen::Vector3d p = p_WZmpModel;
  p.head<2>() += off;
  return p;
}

Eigen::Vector3d Stabiliser::clampIntoFoot(int i, const Pose& X_WS, const Eigen::Vector3d& p_W) const {
  const Side side = static_cast<Side>(i);
  const Eigen::Vector2d lo = limits_.footMin(side).array() + params_.support_margin_m;
  const Eigen::Vector2d hi = limits_.footMax(side).array() - params_.support_margin_m;
  Eigen::Vector3d p_S = X_WS.inverse() * p_W;
  p_S.x() = std::clamp(p_S.x(), lo.x(), std::max(lo.x(), hi.x()));
  p_S.y() = std::clamp(p_S.y(), lo.y(), std::max(lo.y(), hi.y()));
  p_S.z() = 0.0;
  return X_WS * p_S;
}

void Stabiliser::ankleStep(int i, const Pose& X_WS, const Eigen::Vector3d& cop_desired_W,
                           const hw::SensorReadings& r) {
  Eigen::Vector2d rate = -phi_[i] / params_.ankle_return_time_s;
  if (params_.ankle_control && r.in_contact[i]) {
    const double f_z = r.cop[i].normal_force_N;
    const Eigen::Vector3d e_S = X_WS.R.transpose() * (cop_desired_W - r.cop[i].cop_W);
    rate.y() += f_z * e_S.x() / (kp_pitch_ * params_.ankle_damping_time_s);   // toe down moves the COP forward
    rate.x() += -f_z * e_S.y() / (kp_roll_ * params_.ankle_damping_time_s);   // +roll lifts the left edge
  }
  phi_[i] += T_ * rate;
  const double m = params_.max_ankle_correction_rad;
  phi_[i] = phi_[i].cwiseMax(-m).cwiseMin(m);
}

void Stabiliser::update(const gait::GaitSample& s, const Eigen::Vector3d& p_WZmpDesired, const hw::SensorReadings& r) {
  const Eigen::Vector3d off = p_WZmpDesired - s.p_WZmpRef;
  double alpha_d = 0.0;
  if (s.phase == gait::SupportPhase::ssp) {
    const int st = index(s.stance), sw = 1 - st;
    ankleStep(st, s.sole(s.stance), clampIntoFoot(st, s.sole(s.stance), p_WZmpDesired), r);
    ankleStep(sw, s.sole(otherSide(s.stance)), s.sole(otherSide(s.stance)).p, hw::SensorReadings{} /*no contact*/);
    alpha_d = s.stance == Side::Left ? 1.0 : 0.0;
  } else {
    for (int i = 0; i < 2; ++i) {
      const Side side = static_cast<Side>(i);
      const Eigen::Vector2d c = limits_.footCenter(side);
      const Pose& X_WS = s.sole(side);
      const Eigen::Vector3d centre_W = X_WS * Eigen::Vector3d(c.x(), c.y(), 0.0);
      ankleStep(i, X_WS, clampIntoFoot(i, X_WS, centre_W + off), r);
    }
    gait::GaitSample moved = s;
    moved.p_WZmpRef = p_WZmpDesired;
    alpha_d = leftLoadFraction(limits_, moved);
  }
  double rate = -dz_ / params_.force_return_time_s;
  if (params_.force_difference_control) {
    for (int i = 0; i < 2; ++i) {
      const double f = r.in_contact[i] ? r.cop[i].normal_force_N : 0.0;
      f_filtered_[i] = have_forces_ ? f_filtered_[i] + force_alpha_ * (f - f_filtered_[i]) : f;
    }
    have_forces_ = true;
    const double f_L = f_filtered_[0], f_R = f_filtered_[1];
    const double df_m = f_L - f_R, df_d = (2.0 * alpha_d - 1.0) * (f_L + f_R);
    rate += (df_d - df_m) / (K_force_ * params_.force_difference_time_s);
  }
  dz_ = std::clamp(dz_ + T_ * rate, -params_.max_foot_height_correction_m, params_.max_foot_height_correction_m);
}

}  // namespace walk::control
