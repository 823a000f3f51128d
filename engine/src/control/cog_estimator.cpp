#include "walk/control/cog_estimator.hpp"

#include <cmath>
#include <stdexcept>

namespace walk::control {

CogEstimator::CogEstimator(const Model& model, double period_s, double velocity_cutoff_hz)
    : model_(model), period_s_(period_s), kin_(model) {
  if (!model.hasLegs()) throw std::invalid_argument("CogEstimator: robot '" + model.name + "' has no legs");
  if (!(period_s > 0.0)) throw std::invalid_argument("CogEstimator: period_s must be positive");
  // First-order low-pass y += a (x - y), a = T / (tau + T), tau = 1 / (2 pi f_c); f_c <= 0: none.
  alpha_ = velocity_cutoff_hz > 0.0 ? period_s / (1.0 / (2.0 * M_PI * velocity_cutoff_hz) + period_s) : 1.0;
  const int imu = model.frameIndex("imu");
  if (imu >= 0) {
    imu_body_ = model.frames[imu].body;
    R_PImu_ = model.frames[imu].X_BF.R;
  }
}

void CogEstimator::reset(const Eigen::Vector3d& p_WCog, const Eigen::Vector3d& v_WCog) {
  p_WCog_ = p_WCog;
  v_WCog_ = v_WCog;
  have_prev_ = false;
}

void CogEstimator::update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Matrix3d& R_WImu, Side stance,
                          const Pose& X_WStancePlanned) {
  // The IMU's body is the pelvis in the shipped robots; for another body its rotation relative
  // to the pelvis is taken from the kinematics at q (one extra pass).
  Pose X_WP;
  X_WP.R = R_WImu * R_PImu_.transpose();
  forwardKinematics(model_, q, X_WP, kin_);
  if (imu_body_ != 0) {
    // R_WP = R_WImu R_BImu^T R_PB^T with R_PB = X_WP.R^T R_WB from the first pass.
    X_WP.R = R_WImu * R_PImu_.transpose() * kin_.X_WB[imu_body_].R.transpose() * X_WP.R;
    forwardKinematics(model_, q, X_WP, kin_);
  }
  const Eigen::Vector3d p_sole = kin_.X_WF[model_.legs[index(stance)].sole_frame].p;
  const Eigen::Vector3d rel = kin_.p_WCog - p_sole;  // COG relative to the stance sole
  p_WCog_ = X_WStancePlanned.p + rel;
  if (have_prev_ && stance == stance_prev_) v_WCog_ += alpha_ * ((rel - rel_prev_) / period_s_ - v_WCog_);
  rel_prev_ = rel;
  stance_prev_ = stance;
  have_prev_ = true;
}

}  // namespace walk::control
