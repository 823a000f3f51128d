#include "walk/sim/sensors.hpp"

#include <stdexcept>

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
  const int f = model.frameIndex("imu");
  if (f >= 0 && model.frames[f].body == 0) imu_frame_ = f;
}

Wrench Sensors::trueFootWrench(Side side) const {
  const Model& model = world_.model();
  const int foot = model.legs[index(side)].foot_body;
  const Pose X_WA = world_.bodyPose(foot);
  const BodyContact& c = world_.bodyContact(foot);
  Wrench w;
  w.force = X_WA.R.transpose() * c.force_W;
  w.torque = X_WA.R.transpose() * c.momentAbout(X_WA.p);
  return w;
}

void Sensors::sample() {
  const Model& model = world_.model();
  out_.t_s = world_.time();
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const Wrench w = trueFootWrench(side);
    Eigen::Matrix<double, 6, 1> x;
    x << w.force, w.torque;
    if (params_.force_noise_N > 0.0)
      for (int i = 0; i < 3; ++i) x[i] += params_.force_noise_N * normal_(rng_);
    if (params_.torque_noise_Nm > 0.0)
      for (int i = 3; i < 6; ++i) x[i] += params_.torque_noise_Nm * normal_(rng_);
    const Eigen::Matrix<double, 6, 1>& y = ft_filter_[s].update(x);
    out_.ft_A[s].force = y.head<3>();
    out_.ft_A[s].torque = y.tail<3>();
    out_.X_WA[s] = world_.bodyPose(model.legs[s].foot_body);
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
}

}  // namespace walk::sim
