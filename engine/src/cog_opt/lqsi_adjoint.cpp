// LQSI over a whole walk and its adjoint with respect to c_z (see lqsi_adjoint.hpp).
#include "walk/cog_opt/lqsi_adjoint.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "walk/lqsi/pendulum_discretisation.hpp"

namespace walk::cog_opt {

void zohDerivative(double w2, double T, Eigen::Matrix3d& dA, Eigen::Vector3d& dB) {
  // A = [[c0, T s0, 1-c0], [w^2 T s0, c0, -w^2 T s0], [0,0,1]], B = [T - T s0, 1 - c0, T] (4-12)
  // with mu = w^2 T^2: dc0/dmu = s0/2, ds0/dmu = sum_{n>=1} n mu^(n-1)/(2n+1)!.
  const double mu = w2 * T * T;
  const lqsi::PendulumSeries f = lqsi::pendulumSeries(mu);
  double ds0 = 0.0;
  if (std::abs(mu) <= 1.0) {
    double fact = 6.0, p = 1.0;  // (2n+1)! for n = 1
    for (int n = 1; n <= 10; ++n) {
      ds0 += n * p / fact;
      p *= mu;
      fact *= (2.0 * n + 2.0) * (2.0 * n + 3.0);
    }
  } else {
    ds0 = (f.c0 - f.s0) / (2.0 * mu);
  }
  const double T2 = T * T;
  const double dc0 = 0.5 * f.s0 * T2;        // d c0 / d w^2
  const double dTs0 = T * T2 * ds0;          // d (T s0) / d w^2
  const double dw2Ts0 = T * (f.s0 + mu * ds0);  // d (w^2 T s0) / d w^2
  dA << dc0, dTs0, -dc0, dw2Ts0, dc0, -dw2Ts0, 0.0, 0.0, 0.0;
  dB << -dTs0, -dc0, 0.0;
}

LqsiAdjoint::LqsiAdjoint(const lqsi::LqsiParams& params, int max_samples) : params_(params), max_n_(max_samples) {
  if (max_samples < 2) throw std::invalid_argument("LqsiAdjoint: max_samples must be >= 2, got " + std::to_string(max_samples));
  if (params.hold != lqsi::Hold::zero_order) throw std::invalid_argument("LqsiAdjoint: only the zero-order hold is supported");
  if (!(params.dt_s > 0.0) || !(params.R > 0.0)) throw std::invalid_argument("LqsiAdjoint: need dt_s > 0 and R > 0");
  const auto n1 = static_cast<std::size_t>(max_samples) + 1;
  cz_.resize(n1); pz_.resize(n1); w2_.resize(n1);
  A_.resize(n1); dA_.resize(n1); S_.resize(n1); B_.resize(n1); dB_.resize(n1); K_.resize(n1); G_.resize(n1);
  for (auto* v : {&qx_, &qy_, &xs_, &ys_, &lx_, &ly_, &dx_, &dy_, &dlx_, &dly_, &sv_, &q_work_}) v->resize(n1);
  for (auto* v : {&ux_, &uy_, &dux_, &duy_}) v->resize(n1);
}

void LqsiAdjoint::solve(std::span<const double> rx, std::span<const double> ry, std::span<const double> cz,
                        std::span<const double> pz) {
  const std::size_t len = cz.size();
  if (len < 3 || rx.size() != len || ry.size() != len || pz.size() != len)
    throw std::invalid_argument("LqsiAdjoint::solve: zmp_x, zmp_y, cog_z and ground_z need the same length >= 3 (cog_z has " +
                                std::to_string(len) + ")");
  const int n = static_cast<int>(len) - 1;
  if (n > max_n_)
    throw std::invalid_argument("LqsiAdjoint::solve: " + std::to_string(n) + " samples exceed max_samples " + std::to_string(max_n_));
  n_ = n;
  const double T = params_.dt_s, g = params_.gravity_mps2;
  for (int k = 0; k <= n; ++k) {
    cz_[k] = cz[k];
    pz_[k] = pz[k];
    if (!(cz[k] - pz[k] > 0.0))
      throw std::invalid_argument("LqsiAdjoint::solve: c_z - p_z must be positive at sample " + std::to_string(k) + " (value " +
                                  std::to_string(cz[k] - pz[k]) + ")");
  }
  auto accel = [&](int k) { return (cz_[k + 1] - 2.0 * cz_[k] + cz_[k - 1]) / (T * T); };
  for (int k = 0; k < n; ++k) {
    const double a = accel(k == 0 ? 1 : k);
    w2_[k] = (g + a) / (cz_[k] - pz_[k]);  // (4-10)
    lqsi::PendulumStage st;
    lqsi::discretiseZoh(w2_[k], T, st);
    A_[k] = st.A;
    B_[k] = st.B;
    zohDerivative(w2_[k], T, dA_[k], dB_[k]);
  }
  // Terminal weight at the final height (section 4.4.1) and its derivative in w^2.
  w2_[n] = g / (cz_[n] - pz_[n]);
  S_inf_ = lqsi::LqsiController::stationaryRiccati(params_, w2_[n]);
  const double h = 1e-5 * w2_[n];
  dS_inf_ = (lqsi::LqsiController::stationaryRiccati(params_, w2_[n] + h) -
             lqsi::LqsiController::stationaryRiccati(params_, w2_[n] - h)) / (2.0 * h);
  backwardGains();
  const double Q = params_.Q;
  for (int k = 0; k <= n; ++k) {
    qx_[k] = Eigen::Vector3d(0.0, 0.0, -Q * rx[k]);
    qy_[k] = Eigen::Vector3d(0.0, 0.0, -Q * ry[k]);
  }
  xs_[0] = Eigen::Vector3d(rx[0], 0.0, rx[0]);
  ys_[0] = Eigen::Vector3d(ry[0], 0.0, ry[0]);
  linearPass(std::span<const Eigen::Vector3d>(qx_.data(), len), xs_, ux_, lx_);
  linearPass(std::span<const Eigen::Vector3d>(qy_.data(), len), ys_, uy_, ly_);
}

void LqsiAdjoint::backwardGains() {
  const int n = n_;
  const Eigen::Matrix3d& Qx = params_.Qx;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  S_[n] = S_inf_;
  for (int k = n - 1; k >= 0; --k) {
    const Eigen::Matrix3d& A = A_[k];
    const Eigen::Vector3d& B = B_[k];
    const Eigen::Matrix3d& Sn = S_[k + 1];
    const Eigen::Matrix3d AI = A - I;
    Eigen::Matrix3d Qk = AI.transpose() * Qx * AI;
    Qk(2, 2) += params_.Q;                                     // C^T Q C
    const Eigen::Vector3d Nk = AI.transpose() * Qx * B;       // cross term
    const Eigen::Vector3d SB = Sn * B;
    const double G = B.dot(Qx * B) + params_.R + B.dot(SB);  // Rk + B^T S B
    const Eigen::RowVector3d H = Nk.transpose() + SB.transpose() * A;
    K_[k] = H / G;                                            // (4-26)
    G_[k] = G;
    Eigen::Matrix3d S = Qk + A.transpose() * Sn * A - H.transpose() * H / G;  // (4-32)
    S_[k] = 0.5 * (S + S.transpose());
  }
}

void LqsiAdjoint::linearPass(std::span<const Eigen::Vector3d> q, std::vector<Eigen::Vector3d>& x, std::vector<double>& u,
                             std::vector<Eigen::Vector3d>& lambda) {
  const int n = n_;
  // Value function V_k = 1/2 x^T S_k x + s_k^T x: s_k = q_k + A^T s_{k+1} - K^T (B^T s_{k+1}).
  sv_[n] = q[n];
  for (int k = n - 1; k >= 1; --k) {
    const double h = B_[k].dot(sv_[k + 1]);
    sv_[k] = q[k] + A_[k].transpose() * sv_[k + 1] - K_[k].transpose() * h;
  }
  for (int k = 0; k < n; ++k) {
    u[k] = -K_[k].dot(x[k]) - B_[k].dot(sv_[k + 1]) / G_[k];  // (4-25)
    x[k + 1] = A_[k] * x[k] + B_[k] * u[k];
  }
  // Multipliers of the constraints x_{k+1} = A_k x_k + B_k u_k, the cost written on the state
  // increments (4-23). Stationarity in x_k gives the backward recursion
  //   lambda_k = Qx (2 x_k - x_{k-1} - x_{k+1}) + C^T Q p_k + q_k + A_k^T lambda_{k+1},
  // but A_k^T carries the pendulum's unstable mode backwards: the rounding error of lambda_n
  // grows through the whole walk, and the derivative was wrong near the start (41% at 15 ms).
  // The same multipliers from the value function, where the closed loop A - B K contracts:
  //   lambda_k = grad V_k(x_k) + Qx (x_k - x_{k-1}) = S_k x_k + s_k + Qx (x_k - x_{k-1})
  // (with the cost on x_k, u_k the multiplier is grad V_k; the increment form moves the term
  // Qx (x_k - x_{k-1}) of stage k-1 onto x_k). At k = n it is the stationarity condition itself.
  const Eigen::Matrix3d& Qx = params_.Qx;
  for (int k = 1; k <= n; ++k) lambda[k] = S_[k] * x[k] + sv_[k] + Qx * (x[k] - x[k - 1]);
  lambda[0].setZero();  // x_0 is fixed; lambda_0 enters no derivative
}

void LqsiAdjoint::gradient(std::span<const Eigen::Vector3d> gx, std::span<const Eigen::Vector3d> gy, std::span<double> out) {
  const int n = n_;
  const std::size_t len = static_cast<std::size_t>(n) + 1;
  if (gx.size() != len || gy.size() != len || out.size() != len)
    throw std::invalid_argument("LqsiAdjoint::gradient: expected " + std::to_string(len) + " entries per span");
  // Adjoint LQ problems: linear state cost -dPhi/dx, x_0 held.
  for (std::size_t k = 0; k < len; ++k) q_work_[k] = -gx[k];
  dx_[0].setZero();
  linearPass(std::span<const Eigen::Vector3d>(q_work_.data(), len), dx_, dux_, dlx_);
  for (std::size_t k = 0; k < len; ++k) q_work_[k] = -gy[k];
  dy_[0].setZero();
  linearPass(std::span<const Eigen::Vector3d>(q_work_.data(), len), dy_, duy_, dly_);

  const double T = params_.dt_s, g = params_.gravity_mps2;
  const double inv_T2 = 1.0 / (T * T);
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix3d Abar = -(lx_[k + 1] * dx_[k].transpose() + dlx_[k + 1] * xs_[k].transpose() +
                                   ly_[k + 1] * dy_[k].transpose() + dly_[k + 1] * ys_[k].transpose());
    const Eigen::Vector3d Bbar = -(lx_[k + 1] * dux_[k] + dlx_[k + 1] * ux_[k] + ly_[k + 1] * duy_[k] + dly_[k + 1] * uy_[k]);
    const double gw2 = Abar.cwiseProduct(dA_[k]).sum() + Bbar.dot(dB_[k]);
    // w_k^2 = (g + a_m) / (c_z,k - p_z,k), a_m the second difference at m (m = 1 for k = 0).
    const double hk = cz_[k] - pz_[k];
    out[k] += gw2 * (-w2_[k] / hk);
    const int m = k == 0 ? 1 : k;
    const double ga = gw2 / hk * inv_T2;
    out[m - 1] += ga;
    out[m] -= 2.0 * ga;
    out[m + 1] += ga;
  }
  const Eigen::Matrix3d Sbar = -(dx_[n] * xs_[n].transpose() + dy_[n] * ys_[n].transpose());
  const double gw2n = Sbar.cwiseProduct(dS_inf_).sum();
  out[n] += gw2n * (-w2_[n] / (cz_[n] - pz_[n]));
  (void)g;
}

}  // namespace walk::cog_opt
