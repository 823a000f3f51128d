#pragma once
// The LQSI of chapter 4 (walk/lqsi, NOTES.md form) solved over a whole walk together with its
// adjoint: the derivative of any smooth function Phi of the planned horizontal COG states with
// respect to every sample of c_z (5-5..5-7 without the finite difference).
//
// Per horizontal axis the LQSI solution minimises
//   J = sum_{k<n} 1/2 [ (x_{k+1}-x_k)^T Qx (x_{k+1}-x_k) + Q (p_k - r_k)^2 + R u_k^2 ]
//       + 1/2 x_n^T S_inf x_n - Q r_n p_n,       x_{k+1} = A_k x_k + B_k u_k,  x_0 fixed,
// with A_k, B_k the ZOH matrices (4-12) of w_k^2 = (g + a_k) / (c_z,k - p_z,k) (a_k the second
// difference of c_z) and S_inf the stationary Riccati matrix at w^2 = g / (c_z,n - p_z,n).
// Only A_k, B_k and S_inf depend on c_z. By the implicit function theorem on the KKT system
// (Lagrangian L = J + sum lambda_{k+1}^T (A_k x_k + B_k u_k - x_{k+1})):
//   dPhi/dA_k = -(lambda_{k+1} dx_k^T + dlambda_{k+1} x_k^T),
//   dPhi/dB_k = -(lambda_{k+1} du_k + dlambda_{k+1} u_k),     dPhi/dS_inf = -dx_n x_n^T,
// where (dx, du, dlambda) solves the same LQ problem with the linear state cost -dPhi/dx_k and
// x_0 fixed (one more Riccati-gain pass), and lambda, dlambda are the value-function gradients
// (S_k x_k + s_k, shifted to the increment form), not the unstable backward stationarity recursion.
// The chain to c_z goes through dA/dw^2, dB/dw^2 (analytic series), w_k^2 and the
// second-difference stencil; dS_inf/dw^2 is a central difference of the stationary Riccati
// solution (one scalar, two DARE solves).
//
// Both axes share A_k, B_k and the gains. Zero-order hold only. Storage is sized at
// construction; solve() and gradient() do not allocate.
#include <span>
#include <vector>

#include <Eigen/Core>

#include "walk/lqsi/lqsi_controller.hpp"

namespace walk::cog_opt {

class LqsiAdjoint {
 public:
  // max_samples: the largest n (stages) solve() will be given.
  LqsiAdjoint(const lqsi::LqsiParams& params, int max_samples);

  // Plans both axes over n+1 samples (all spans the same length), from rest on the first
  // reference: x_0 = [r_0, 0, r_0]. Throws std::invalid_argument naming the sample when
  // c_z <= p_z.
  void solve(std::span<const double> zmp_x_m, std::span<const double> zmp_y_m,
             std::span<const double> cog_z_m, std::span<const double> ground_z_m);

  int samples() const { return n_; }
  // State [c, c_dot, p] of each axis at sample k in [0, samples()].
  const Eigen::Vector3d& stateX(int k) const { return xs_[k]; }
  const Eigen::Vector3d& stateY(int k) const { return ys_[k]; }

  // dPhi/dc_z,k for every sample, given dPhi/dx_k and dPhi/dy_k (each [d/dc, d/dc_dot, d/dp],
  // k = 0..n). Adds into dphi_dcz (n+1 entries).
  void gradient(std::span<const Eigen::Vector3d> dphi_dx, std::span<const Eigen::Vector3d> dphi_dy,
                std::span<double> dphi_dcz);

 private:
  void backwardGains();
  // Value-function linear terms, forward pass and constraint multipliers for one axis and linear
  // state costs q (n+1 entries); x[0] is the given initial state.
  void linearPass(std::span<const Eigen::Vector3d> q, std::vector<Eigen::Vector3d>& x, std::vector<double>& u,
                  std::vector<Eigen::Vector3d>& lambda);

  lqsi::LqsiParams params_;
  int max_n_;
  int n_ = 0;
  std::vector<double> cz_, pz_, w2_;
  std::vector<Eigen::Matrix3d> A_, dA_, S_;
  std::vector<Eigen::Vector3d> B_, dB_;
  std::vector<Eigen::RowVector3d> K_;
  std::vector<double> G_;
  Eigen::Matrix3d S_inf_, dS_inf_;
  // Per-axis work.
  std::vector<Eigen::Vector3d> qx_, qy_, xs_, ys_, lx_, ly_, dx_, dy_, dlx_, dly_, sv_, q_work_;
  std::vector<double> ux_, uy_, dux_, duy_;
};

// d(c0)/d(w^2), d(s0)/d(w^2) of the ZOH pendulum functions (pendulum_discretisation.hpp) and
// the resulting dA/dw^2, dB/dw^2 (x coordinates [c, c_dot, p]).
void zohDerivative(double omega_sq_per_s2, double dt_s, Eigen::Matrix3d& dA, Eigen::Vector3d& dB);

}  // namespace walk::cog_opt
