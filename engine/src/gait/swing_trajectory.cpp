// Polynomial swing-foot trajectory clearing the terrain.
#include "walk/gait/swing_trajectory.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "walk/lqsi/zmp_reference.hpp"

namespace walk::gait {

using lqsi::smoothStep9;
using lqsi::smoothStep9Derivative;

double swingTopHeight(const terrain::Terrain& terrain, const GaitLimits& limits, Side side,
                      const Pose& X_start, const Pose& X_end, double swing_height_m,
                      const SwingOptions& options) {
  const Eigen::Vector2d lo = limits.footMin(side), hi = limits.footMax(side);
  const Eigen::Vector3d local[5] = {{hi.x(), hi.y(), 0.0}, {hi.x(), lo.y(), 0.0}, {lo.x(), lo.y(), 0.0},
                                    {lo.x(), hi.y(), 0.0}, {0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.0}};
  // How far the corners of a tilted sole reach below its origin.
  double drop = 0.0;
  for (const Pose* X : {&X_start, &X_end}) {
    for (const auto& c : local) drop = std::max(drop, -(X->R * c).z());
  }
  double highest = std::max(X_start.p.z(), X_end.p.z());
  const int n = std::max(2, options.path_samples);
  const double yaw0 = std::atan2(X_start.R(1, 0), X_start.R(0, 0));
  const double dyaw = std::remainder(std::atan2(X_end.R(1, 0), X_end.R(0, 0)) - yaw0, 2.0 * M_PI);
  for (int k = 0; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    const Eigen::Vector2d p = X_start.p.head<2>() + u * (X_end.p.head<2>() - X_start.p.head<2>());
    const double yaw = yaw0 + u * dyaw, c = std::cos(yaw), s = std::sin(yaw);
    for (const auto& q : local) {
      const double x = p.x() + c * q.x() - s * q.y(), y = p.y() + s * q.x() + c * q.y();
      highest = std::max(highest, terrain.groundHeight(x, y));
    }
  }
  return highest + drop + swing_height_m;
}

SwingTrajectory::SwingTrajectory(const Pose& X_start, const Pose& X_end, double duration_s, double top_z_m,
                                 const SwingOptions& options)
    : X0_(X_start), X1_(X_end), duration_s_(duration_s), top_z_m_(top_z_m), rise_(options.rise_fraction) {
  if (!(duration_s > 0.0)) throw std::invalid_argument("SwingTrajectory: duration must be > 0");
  if (!(rise_ > 0.0 && rise_ <= 0.5)) throw std::invalid_argument("SwingTrajectory: rise_fraction must be in (0, 0.5]");
  if (!(top_z_m >= std::max(X_start.p.z(), X_end.p.z()))) {
    throw std::invalid_argument("SwingTrajectory: top height " + std::to_string(top_z_m) +
                                " m is below the start or end");
  }
  const Eigen::AngleAxisd aa(X_start.R.transpose() * X_end.R);
  axis_R01_ = aa.axis();
  angle_R01_ = aa.angle();
}

SwingTrajectory::State SwingTrajectory::at(double t_s) const {
  const double T = duration_s_;
  const double tau = std::clamp(t_s / T, 0.0, 1.0);
  State st;
  const double s = smoothStep9(tau), ds = smoothStep9Derivative(tau) / T;
  st.X_WSole.p.head<2>() = X0_.p.head<2>() + s * (X1_.p.head<2>() - X0_.p.head<2>());
  st.v_WSole.head<2>() = ds * (X1_.p.head<2>() - X0_.p.head<2>());
  const double a = rise_;
  if (tau <= a) {
    const double u = tau / a;
    st.X_WSole.p.z() = X0_.p.z() + (top_z_m_ - X0_.p.z()) * smoothStep9(u);
    st.v_WSole.z() = (top_z_m_ - X0_.p.z()) * smoothStep9Derivative(u) / (a * T);
  } else if (tau >= 1.0 - a) {
    const double u = (tau - (1.0 - a)) / a;
    st.X_WSole.p.z() = top_z_m_ + (X1_.p.z() - top_z_m_) * smoothStep9(u);
    st.v_WSole.z() = (X1_.p.z() - top_z_m_) * smoothStep9Derivative(u) / (a * T);
  } else {
    st.X_WSole.p.z() = top_z_m_;
  }
  st.X_WSole.R = X0_.R * Eigen::AngleAxisd(s * angle_R01_, axis_R01_).toRotationMatrix();
  st.w_WSole = X0_.R * axis_R01_ * (angle_R01_ * ds);
  return st;
}

}  // namespace walk::gait
