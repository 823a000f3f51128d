#pragma once
// COG state estimate from the encoders and the IMU, anchored at the stance foot: forward
// kinematics of the measured joints with the pelvis orientation that the IMU reports
// (R_WPelvis = R_WImu R_PImu^T), translated so that the stance sole lies on its planned foothold
// (the foot is assumed not to slip). The COG velocity is the difference of the COG relative to
// the stance sole over one cycle (so it does not jump when the stance foot changes), low-passed.
// No allocation after construction.
#include <Eigen/Core>

#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/model/model.hpp"

namespace walk::control {

class CogEstimator {
 public:
  // Throws std::invalid_argument for a model without legs or a non-positive period.
  CogEstimator(const Model& model, double period_s, double velocity_cutoff_hz);

  void reset(const Eigen::Vector3d& p_WCog, const Eigen::Vector3d& v_WCog);
  // One cycle: measured joints q, IMU orientation R_WImu, the stance side and its planned sole pose.
  void update(const Eigen::Ref<const Eigen::VectorXd>& q, const Eigen::Matrix3d& R_WImu, Side stance,
              const Pose& X_WStancePlanned);

  const Eigen::Vector3d& p_WCog() const { return p_WCog_; }
  const Eigen::Vector3d& v_WCog() const { return v_WCog_; }
  const KinematicsData& kinematics() const { return kin_; }

 private:
  const Model& model_;
  double period_s_, alpha_;
  Eigen::Matrix3d R_PImu_ = Eigen::Matrix3d::Identity();
  int imu_body_ = 0;
  KinematicsData kin_;
  Eigen::Vector3d p_WCog_ = Eigen::Vector3d::Zero(), v_WCog_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d rel_prev_ = Eigen::Vector3d::Zero();
  Side stance_prev_ = Side::Left;
  bool have_prev_ = false;
};

}  // namespace walk::control
