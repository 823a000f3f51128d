#include "walk/sim/sensors.hpp"

#include <stdexcept>

#include <Eigen/Geometry>

namespace walk::sim {

Sensors::Sensors(const World& world, const SensorParams& params)
    : world_(world), params_(params), rng_(params.seed) {
  if (params.force_noise_N < 0.0 || params.torque_noise_Nm < 0.0 || params.gyro_noise_rad_s < 0.0 ||
      params.accel_noise_m_s2 < 0.0)
    throw std::invalid_argument("Sensors: noise standard deviations must be >= 0");
  const Model& model = world.model();
  if (!model.hasLegs()) throw std::invalid_argument("Sensors: model '" + model.name + "' has no legs");
  for (auto& f : ft_filter_) f.configure(params.ft_cutoff_hz, world.dt());
  const double weight_N = model.total_mass_kg * world.params().gravity_W.norm();
  contact_threshold_N_ = params.contact_threshold_N >= 0.0 ? params.contact_threshold_N : 0.05 * weight_N;
  const auto finite = [](const Eigen::Vector3d& v) { return v.allFinite(); };
  for (int i = 0; i < 2; ++i)
    if (!finite(params.force_bias_N[i]) || !finite(params.torque_bias_Nm[i]))
      throw std::invalid_argument("Sensors: F/T bias must be finite");
  if (!finite(params.gyro_bias_rad_s) || !finite(params.accel_bias_m_s2) || !finite(params.imu_tilt_bias_rad))
    throw std::invalid_argument("Sensors: IMU bias must be finite");
  for (int i = 0; i < 2; ++i)
    ft_bias_ = ft_bias_ || !params.force_bias_N[i].isZero(0.0) || !params.torque_bias_Nm[i].isZero(0.0);
  imu_rate_bias_ = !params.gyro_bias_rad_s.isZero(0.0) || !params.accel_bias_m_s2.isZero(0.0);
  imu_tilt_bias_ = !params.imu_tilt_bias_rad.isZero(0.0);
  if (imu_tilt_bias_) {
    const double a = params.imu_tilt_bias_rad.norm();
    R_tilt_ = Eigen::AngleAxisd(a, params.imu_tilt_bias_rad / a).toRotationMatrix();
  }
  const int f = model.frameIndex("imu");
  if (f >= 0 && model.frames[f].body == 0) imu_frame_ = f;
}

namespace {

// The ground's wrench on a foot in its sensor frame A (at X_WA).
Wrench footWrench(const World& world, int foot, const Pose& X_WA) {
  const BodyContact& c = world.bodyContact(foot);
  Wrench w;
  w.force = X_WA.R.transpose() * c.force_W;
  w.torque = X_WA.R.transpose() * c.momentAbout(X_WA.p);
  return w;
}

}  // namespace

Wrench Sensors::trueFootWrench(Side side) const {
  const int foot = world_.model().legs[index(side)].foot_body;
  return footWrench(world_, foot, world_.bodyPose(foot));
}

void Sensors::sample() {
  const Model& model = world_.model();
  out_.t_s = world_.time();
  for (int s = 0; s < 2; ++s) {
    const int foot = model.legs[s].foot_body;
    out_.X_WA[s] = world_.bodyPose(foot);  // once per foot and step: the wrench and the COP use it
    const Wrench w = footWrench(world_, foot, out_.X_WA[s]);
    Eigen::Matrix<double, 6, 1> x;
    x << w.force, w.torque;
    if (params_.force_noise_N > 0.0)
      for (int i = 0; i < 3; ++i) x[i] += params_.force_noise_N * normal_(rng_);
    if (params_.torque_noise_Nm > 0.0)
      for (int i = 3; i < 6; ++i) x[i] += params_.torque_noise_Nm * normal_(rng_);
    if (ft_bias_) {
      x.head<3>() += params_.force_bias_N[s];
      x.tail<3>() += params_.torque_bias_Nm[s];
    }
    const Eigen::Matrix<double, 6, 1>& y = ft_filter_[s].update(x);
    out_.ft_A[s].force = y.head<3>();
    out_.ft_A[s].torque = y.tail<3>();
    const Pose X_WS = out_.X_WA[s] * model.frames[model.legs[s].sole_frame].X_BF;
    out_.cop[s] = footCop(out_.X_WA[s], X_WS, out_.ft_A[s].force, out_.ft_A[s].torque);
    out_.in_contact[s] = out_.cop[s].normal_force_N > contact_threshold_N_;
  }
  out_.zmp = measuredZmp(out_.cop.data(), out_.in_contact.data());

  // IMU.
  const Pose X_WP = world_.pelvisPose();
  const Pose X_WI = imu_frame_ >= 0 ? X_WP * model.frames[imu_frame_].X_BF : X_WP;
  const Eigen::Vector3d v_W = world_.pelvisPointVelocity_W(X_WI.p);
  const Eigen::Vector3d a_W = have_prev_ ? Eigen::Vector3d((v_W - v_prev_W_) / world_.dt()) : Eigen::Vector3d::Zero();
  v_prev_W_ = v_W;
  have_prev_ = true;
  out_.R_WImu = X_WI.R;
  out_.omega_Imu = X_WI.R.transpose() * world_.pelvisAngularVelocity_W();
  out_.specific_force_Imu = X_WI.R.transpose() * (a_W - world_.params().gravity_W);
  for (int i = 0; i < 3; ++i) {
    if (params_.gyro_noise_rad_s > 0.0) out_.omega_Imu[i] += params_.gyro_noise_rad_s * normal_(rng_);
    if (params_.accel_noise_m_s2 > 0.0) out_.specific_force_Imu[i] += params_.accel_noise_m_s2 * normal_(rng_);
  }
  if (imu_rate_bias_) {
    out_.omega_Imu += params_.gyro_bias_rad_s;
    out_.specific_force_Imu += params_.accel_bias_m_s2;
  }
  if (imu_tilt_bias_) out_.R_WImu = X_WI.R * R_tilt_;
}

}  // namespace walk::sim
