#pragma once
// Rigid transform X_AB: pose of frame B in frame A (rotation R_AB, position p_AB).
// p_A = X_AB * p_B = R_AB p_B + p_AB.  Composition X_AC = X_AB * X_BC.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace walk {

struct Pose {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p = Eigen::Vector3d::Zero();

  static Pose Identity() { return {}; }
  Pose operator*(const Pose& other) const { return {R * other.R, R * other.p + p}; }
  Eigen::Vector3d operator*(const Eigen::Vector3d& v) const { return R * v + p; }
  Pose inverse() const {
    Pose out;
    out.R = R.transpose();
    out.p = -(out.R * p);
    return out;
  }
};

// Rotation by angle_rad about a unit axis (Rodrigues).
inline Eigen::Matrix3d axisAngle(const Eigen::Vector3d& unit_axis, double angle_rad) {
  return Eigen::AngleAxisd(angle_rad, unit_axis).toRotationMatrix();
}

// Roll-pitch-yaw (URDF convention: R = Rz(yaw) Ry(pitch) Rx(roll)).
inline Eigen::Matrix3d rpy(double roll_rad, double pitch_rad, double yaw_rad) {
  return (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// Skew-symmetric matrix [v]x so that [v]x w = v x w.
inline Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// Rotation error as a rotation vector: the axis*angle that takes R_current to R_target,
// expressed in the world frame (log of R_target R_current^T).
inline Eigen::Vector3d rotationError(const Eigen::Matrix3d& R_target, const Eigen::Matrix3d& R_current) {
  const Eigen::AngleAxisd aa(R_target * R_current.transpose());
  return aa.axis() * aa.angle();
}

}  // namespace walk
