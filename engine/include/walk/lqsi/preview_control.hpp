// Baseline: the cart-table preview servo of Kajita et al. (ICRA 2003), constant height z_c.
// Per axis, state x = [c, c_dot, c_ddot], input u = jerk, output p = c - (z_c/g) c_ddot:
//     x_{k+1} = A x_k + b u_k,  A = [[1,T,T^2/2],[0,1,T],[0,0,1]],  b = [T^3/6, T^2/2, T]^T
// Cost sum Qe e_k^2 + dx^T Qx dx + R du^2 on the error-integrating (incremental) system, whose
// optimal law is
//     u_k = -Gi sum_{i<=k} (p_i - p_ref_i) - Gx x_k - sum_{j=1..NL} Gp_j p_ref_{k+j}.
// Defaults as NOTES.md: Qe = 1, Qx = 0, R = 1e-6, T = 5 ms, preview 1.6 s.
// Gains are computed once (construction); step() does not allocate.
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "walk/lqsi/pendulum_discretisation.hpp"

namespace walk::lqsi {

struct PreviewParams {
  double dt_s = 0.005;
  double cog_height_m = 0.2;  // z_c = mean of (c_z - p_z)
  double Qe = 1.0;
  double Qx = 0.0;            // weight on each state increment (Qx * I)
  double R = 1e-6;
  double preview_s = 1.6;
  double gravity_mps2 = kGravity_mps2;
};

struct PreviewAxisState {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();  // [c, c_dot, c_ddot]
  double error_sum_m = 0.0;                      // sum_{i<k} (p_i - p_ref_i)
};

class PreviewController {
 public:
  explicit PreviewController(const PreviewParams& params);

  // Number of future samples NL the law reads (r_{k+1} .. r_{k+NL}).
  int previewSamples() const { return static_cast<int>(Gp_.size()); }
  const PreviewParams& params() const { return params_; }

  // The model ZMP p = c - (z_c/g) c_ddot of a state.
  double zmp(const Eigen::Vector3d& x) const { return c_.dot(x); }

  // One control step: ref[0] = r_k, ref[j] = r_{k+j}, size >= previewSamples() + 1.
  // Advances the axis state to k+1 and returns the jerk applied.
  double step(PreviewAxisState& s, std::span<const double> ref) const;

  double integralGain() const { return Gi_; }
  const Eigen::RowVector3d& stateGain() const { return Gx_; }
  const std::vector<double>& previewGains() const { return Gp_; }

 private:
  PreviewParams params_;
  Eigen::Matrix3d A_;
  Eigen::Vector3d b_;
  Eigen::RowVector3d c_;
  double Gi_ = 0.0;
  Eigen::RowVector3d Gx_;
  std::vector<double> Gp_;
};

}  // namespace walk::lqsi
