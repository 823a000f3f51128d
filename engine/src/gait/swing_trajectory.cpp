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

bool swingFollowsSlope(const Pose& X_start, const Pose& X_end, const SwingOptions& options) {
  constexpr double kTilted = 1e-6;  // 1 - cos(tilt)
  return options.follow_slope && (X_start.R(2, 2) < 1.0 - kTilted || X_end.R(2, 2) < 1.0 - kTilted);
}

double swingLiftAboveLine(const terrain::Terrain& terrain, const GaitLimits& limits, Side side,
                          const Pose& X_start, const Pose& X_end, double swing_height_m,
                          const SwingOptions& options) {
  const Eigen::Vector2d lo = limits.footMin(side), hi = limits.footMax(side);
  const Eigen::Vector3d local[5] = {{hi.x(), hi.y(), 0.0}, {hi.x(), lo.y(), 0.0}, {lo.x(), lo.y(), 0.0},
                                    {lo.x(), hi.y(), 0.0}, {0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.0}};
  const Eigen::AngleAxisd aa(X_start.R.transpose() * X_end.R);
  // 4x denser than the plateau's sampling: the line passes close to an edge of the terrain (the
  // ramp's top) that a plateau clears by construction.
  const int n = 4 * std::max(2, options.path_samples);
  double need = 0.0;  // how far the terrain rises above the foot's corners on the line
  for (int k = 0; k <= n; ++k) {
    const double u = static_cast<double>(k) / n;
    const Eigen::Vector3d p = X_start.p + u * (X_end.p - X_start.p);
    const Eigen::Matrix3d R = X_start.R * Eigen::AngleAxisd(u * aa.angle(), aa.axis()).toRotationMatrix();
    for (const auto& c : local) {
      const Eigen::Vector3d corner = p + R * c;
      need = std::max(need, terrain.groundHeight(corner.x(), corner.y(), corner.z() + 0.5) - corner.z());
    }
  }
  return need + swing_height_m;
}

namespace {

// Horizontal progress of a swing whose horizontal blend ends at fraction h of the SSP, and its rate
// per unit of tau.
double horizontalProgress(double tau, double h) { return tau >= h ? 1.0 : smoothStep9(tau / h); }
double horizontalRate(double tau, double h) { return tau >= h ? 0.0 : smoothStep9Derivative(tau / h) / h; }

}  // namespace

double swingDescentFraction(const terrain::Terrain& terrain, const GaitLimits& limits, Side side,
                            const Pose& X_start, const Pose& X_end, double duration_s, double top_z_m,
                            const SwingOptions& options, double* horizontal_end_fraction_out) {
  const double a = options.rise_fraction;
  if (horizontal_end_fraction_out) *horizontal_end_fraction_out = options.horizontal_end_fraction;
  if (!(options.edge_lag_s > 0.0) || swingFollowsSlope(X_start, X_end, options) || !(duration_s > 0.0)) return a;
  const Eigen::Vector2d m(options.edge_margin_m, options.edge_margin_m);
  const Eigen::Vector2d lo = limits.footMin(side) - m, hi = limits.footMax(side) + m;
  // The foot rectangle (grown by the margin) as a 5 x 3 grid (corners, edge points, centre).
  constexpr int kNx = 5, kNy = 3;
  const Eigen::Vector2d dxy = X_end.p.head<2>() - X_start.p.head<2>();
  const double yaw0 = std::atan2(X_start.R(1, 0), X_start.R(0, 0));
  const double dyaw = std::remainder(std::atan2(X_end.R(1, 0), X_end.R(0, 0)) - yaw0, 2.0 * M_PI);
  const double z1 = X_end.p.z(), z_land_tol = 1e-3;
  const int n = 4 * std::max(2, options.path_samples);
  const double d_min = std::clamp(options.min_descent_fraction, 0.01, a);
  // The longest descent (from a down to d_min) whose lagged foot clears, with the horizontal
  // blend ending at h; d_min when none does.
  auto descentFor = [&](double h) {
    double d = a;
    for (;; d -= 0.025) {
      if (d < d_min) d = d_min;
      bool clear = true;
      for (int k = 0; k <= n && clear; ++k) {
        const double tau = 1.0 - d + d * k / n;
        const double s = horizontalProgress(tau, h), v = horizontalRate(tau, h) / duration_s;
        // The flat sole's height in the descent (toe-off only raises points behind the toe).
        const double z = top_z_m + (z1 - top_z_m) * smoothStep9(k / static_cast<double>(n));
        const Eigen::Vector2d p = X_start.p.head<2>() + (s - options.edge_lag_s * v) * dxy;
        const double yaw = yaw0 + s * dyaw, c = std::cos(yaw), sn = std::sin(yaw);
        for (int ix = 0; ix < kNx && clear; ++ix) {
          for (int iy = 0; iy < kNy; ++iy) {
            const double qx = lo.x() + (hi.x() - lo.x()) * ix / (kNx - 1), qy = lo.y() + (hi.y() - lo.y()) * iy / (kNy - 1);
            const double g = terrain.groundHeight(p.x() + c * qx - sn * qy, p.y() + sn * qx + c * qy);
            if (g > z1 + z_land_tol && z < g + options.edge_clearance_m) {
              clear = false;
              break;
            }
          }
        }
      }
      if (clear || d <= d_min) return d;
    }
  };
  const double h0 = options.horizontal_end_fraction;
  double best_d = descentFor(h0), best_h = h0;
  // Shortened: the horizontal motion ending earlier, while the descent does not overlap the rise.
  const double h_min = std::max(options.min_horizontal_end_fraction, a + 0.05);
  for (double h = h0 - 0.05; best_d < a && h >= h_min - 1e-9; h -= 0.05) {
    const double d = descentFor(h);
    if (d > best_d + 1e-9) best_d = d, best_h = h;
  }
  if (horizontal_end_fraction_out) *horizontal_end_fraction_out = best_h;
  return best_d;
}

double liftOffHeelPitch(const HeelLiftOptions& options, const GaitLimits& limits, const Pose& X_lift,
                        const Pose& X_stance) {
  if (!options.enabled) return 0.0;
  if (options.flat_lift_off_on_level_ground) {
    const double min_cos = std::cos(options.level_tilt_tolerance_rad);
    if (std::abs(X_lift.p.z() - X_stance.p.z()) <= options.level_height_tolerance_m && X_lift.R(2, 2) >= min_cos &&
        X_stance.R(2, 2) >= min_cos)
      return 0.0;
  }
  const double behind = -(X_stance.inverse() * X_lift.p).x();
  if (!(behind > options.min_behind_fraction * limits.footLength())) return 0.0;
  double pitch = options.lift_off_pitch_rad;
  const double riser_m = X_stance.p.z() - X_lift.p.z();
  const double toe_x = limits.foot_max_S.x();
  if (options.step_up_rise_fraction > 0.0 && riser_m > 0.0 && toe_x > 0.0) {
    const double rise_m = options.step_up_rise_fraction * riser_m;
    const double roll = std::asin(std::min(1.0, rise_m / toe_x));
    pitch = std::max(pitch, std::min(roll, options.max_lift_off_pitch_rad));
  }
  return pitch;
}

double swingPeakHeelPitch(const HeelLiftOptions& options, double lift_off_pitch_rad) {
  if (lift_off_pitch_rad <= options.lift_off_pitch_rad) return options.peak_pitch_rad;
  return lift_off_pitch_rad + std::max(0.0, options.peak_pitch_rad - options.lift_off_pitch_rad);
}

Pose heelLiftPose(const Pose& X_W, double pitch_rad, double toe_x_m) {
  if (pitch_rad == 0.0) return X_W;
  const double c = std::cos(pitch_rad), sn = std::sin(pitch_rad);
  Pose out;
  out.p = X_W.p + X_W.R * Eigen::Vector3d(toe_x_m * (1.0 - c), 0.0, toe_x_m * sn);
  out.R = X_W.R * Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()).toRotationMatrix();
  return out;
}

SwingTrajectory::SwingTrajectory(const Pose& X_start, const Pose& X_end, double duration_s, double top_z_m,
                                 const SwingOptions& options, const ToeOff& toe_off)
    : X0_(X_start), X1_(X_end), duration_s_(duration_s), top_z_m_(top_z_m), rise_(options.rise_fraction),
      descent_(options.descent_fraction > 0.0 ? options.descent_fraction : options.rise_fraction),
      horizontal_end_(options.horizontal_end_fraction), toe_off_(toe_off) {
  if (!(toe_off.start_pitch_rad >= 0.0 && toe_off.pitch_rad >= toe_off.start_pitch_rad && toe_off.pitch_rad < 1.5))
    throw std::invalid_argument("SwingTrajectory: toe-off needs 0 <= start_pitch_rad <= pitch_rad < 1.5, got " +
                                std::to_string(toe_off.start_pitch_rad) + ", " + std::to_string(toe_off.pitch_rad));
  if (!(toe_off.peak_fraction > 0.0 && toe_off.peak_fraction < toe_off.end_fraction && toe_off.end_fraction <= 1.0))
    throw std::invalid_argument("SwingTrajectory: toe-off needs 0 < peak_fraction < end_fraction <= 1, got " +
                                std::to_string(toe_off.peak_fraction) + ", " + std::to_string(toe_off.end_fraction));
  if (!(duration_s > 0.0)) throw std::invalid_argument("SwingTrajectory: duration must be > 0");
  if (!(horizontal_end_ > 0.0 && horizontal_end_ <= 1.0))
    throw std::invalid_argument("SwingTrajectory: horizontal_end_fraction must be in (0, 1], got " + std::to_string(horizontal_end_));
  if (!(rise_ > 0.0 && rise_ <= 0.5)) throw std::invalid_argument("SwingTrajectory: rise_fraction must be in (0, 0.5]");
  if (!(descent_ > 0.0 && rise_ + descent_ <= 1.0))
    throw std::invalid_argument("SwingTrajectory: descent_fraction " + std::to_string(descent_) +
                                " must be > 0 with rise_fraction + descent_fraction <= 1");
  follow_slope_ = swingFollowsSlope(X_start, X_end, options);
  if (follow_slope_ && !(top_z_m >= 0.0)) {
    throw std::invalid_argument("SwingTrajectory: the lift above the start-to-end line must be >= 0, got " +
                                std::to_string(top_z_m) + " m");
  }
  if (!follow_slope_ && !(top_z_m >= std::max(X_start.p.z(), X_end.p.z()))) {
    throw std::invalid_argument("SwingTrajectory: top height " + std::to_string(top_z_m) +
                                " m is below the start or end");
  }
  const Eigen::AngleAxisd aa(X_start.R.transpose() * X_end.R);
  axis_R01_ = aa.axis();
  angle_R01_ = aa.angle();
}

double SwingTrajectory::toeOffPitch(double t_s, double* rate) const {
  const double T = duration_s_, tau = std::clamp(t_s / T, 0.0, 1.0);
  const double a = toe_off_.peak_fraction, b = toe_off_.end_fraction, phi = toe_off_.pitch_rad;
  const double phi0 = toe_off_.start_pitch_rad;
  double p = 0.0, dp = 0.0;
  if (phi > 0.0 && tau < a) {
    p = phi0 + (phi - phi0) * smoothStep9(tau / a);
    dp = (phi - phi0) * smoothStep9Derivative(tau / a) / (a * T);
  } else if (phi > 0.0 && tau < b) {
    p = phi * (1.0 - smoothStep9((tau - a) / (b - a)));
    dp = -phi * smoothStep9Derivative((tau - a) / (b - a)) / ((b - a) * T);
  }
  if (rate) *rate = dp;
  return p;
}

SwingTrajectory::State SwingTrajectory::at(double t_s) const {
  const double T = duration_s_;
  const double tau = std::clamp(t_s / T, 0.0, 1.0);
  State st;
  const double s = horizontalProgress(tau, horizontal_end_), ds = horizontalRate(tau, horizontal_end_) / T;
  st.X_WSole.p.head<2>() = X0_.p.head<2>() + s * (X1_.p.head<2>() - X0_.p.head<2>());
  st.v_WSole.head<2>() = ds * (X1_.p.head<2>() - X0_.p.head<2>());
  const double a = rise_;
  if (follow_slope_) {
    // Start-to-end line at the horizontal progress plus the lift H b(tau).
    double b = 1.0, db = 0.0;
    if (tau <= a) {
      b = smoothStep9(tau / a), db = smoothStep9Derivative(tau / a) / (a * T);
    } else if (tau >= 1.0 - a) {
      const double u = (tau - (1.0 - a)) / a;
      b = 1.0 - smoothStep9(u), db = -smoothStep9Derivative(u) / (a * T);
    }
    const double dz = X1_.p.z() - X0_.p.z();
    st.X_WSole.p.z() = X0_.p.z() + dz * s + top_z_m_ * b;
    st.v_WSole.z() = dz * ds + top_z_m_ * db;
  } else if (tau <= a) {
    const double u = tau / a;
    st.X_WSole.p.z() = X0_.p.z() + (top_z_m_ - X0_.p.z()) * smoothStep9(u);
    st.v_WSole.z() = (top_z_m_ - X0_.p.z()) * smoothStep9Derivative(u) / (a * T);
  } else if (tau >= 1.0 - descent_) {
    const double d = descent_, u = (tau - (1.0 - d)) / d;
    st.X_WSole.p.z() = top_z_m_ + (X1_.p.z() - top_z_m_) * smoothStep9(u);
    st.v_WSole.z() = (X1_.p.z() - top_z_m_) * smoothStep9Derivative(u) / (d * T);
  } else {
    st.X_WSole.p.z() = top_z_m_;
  }
  st.X_WSole.R = X0_.R * Eigen::AngleAxisd(s * angle_R01_, axis_R01_).toRotationMatrix();
  st.w_WSole = X0_.R * axis_R01_ * (angle_R01_ * ds);
  double dphi = 0.0;
  const double phi = toeOffPitch(t_s, &dphi);
  if (phi != 0.0 || dphi != 0.0) {
    // Rotation about the toe line: R = R_b Ry(phi), p = p_b + R_b (t - Ry(phi) t), t = (toe_x, 0, 0).
    const double c = std::cos(phi), sn = std::sin(phi), x = toe_off_.toe_x_m;
    const Eigen::Vector3d d_B(x * (1.0 - c), 0.0, x * sn);            // t - Ry(phi) t
    const Eigen::Vector3d dd_B(x * sn * dphi, 0.0, x * c * dphi);      // its rate (sole frame)
    const Eigen::Matrix3d R_b = st.X_WSole.R;
    const Eigen::Vector3d d_W = R_b * d_B;
    st.X_WSole.p += d_W;
    st.v_WSole += st.w_WSole.cross(d_W) + R_b * dd_B;
    st.X_WSole.R = R_b * Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitY()).toRotationMatrix();
    st.w_WSole += R_b * Eigen::Vector3d(0.0, dphi, 0.0);
  }
  return st;
}

}  // namespace walk::gait
