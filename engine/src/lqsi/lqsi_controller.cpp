// LQSI finite-horizon recursion (4-25..4-38 in the form of NOTES.md) and its forward pass.
//
// The recursion is evaluated in z = [d, c_dot, p], d = c - p (x = P z). There A_k is
// blockdiag(Phi_k, 1) and B_k = [-phi12, 1 - phi22, T], so every product of the header's
// formulas reduces to a few scalar terms; the results are the same gains expressed in z:
//   K_x = K_z P^-1,  S_x = P^-T S_z P^-1,  Qx_z = P^T Qx P,  v and C unchanged (C P = C, v_N = C^T Q r_N).
#include "walk/lqsi/lqsi_controller.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "walk/lqsi/riccati.hpp"

namespace walk::lqsi {

namespace {

[[noreturn]] void badSample(const char* what, int k, double value) {
  throw std::invalid_argument(std::string("LqsiController::plan: ") + what + " at window sample " +
                              std::to_string(k) + " (value " + std::to_string(value) + ")");
}

// P = [[1,0,1],[0,1,0],[0,0,1]] maps z = [c - p, c_dot, p] to x = [c, c_dot, p].
Eigen::Matrix3d zToX() {
  Eigen::Matrix3d P = Eigen::Matrix3d::Identity();
  P(0, 2) = 1.0;
  return P;
}

}  // namespace

LqsiController::LqsiController(const LqsiParams& params, int max_samples)
    : params_(params), max_n_(max_samples) {
  if (max_samples < 1) {
    throw std::invalid_argument("LqsiController: max_samples must be >= 1, got " +
                                std::to_string(max_samples));
  }
  if (!(params.dt_s > 0.0) || !(params.R > 0.0) || !(params.Q >= 0.0) || !params.Qx.allFinite()) {
    throw std::invalid_argument("LqsiController: need dt_s > 0, R > 0, Q >= 0 and finite Qx");
  }
  const Eigen::Matrix3d P = zToX();
  Qz_ = P.transpose() * params.Qx * P;
  Qz_ = 0.5 * (Qz_ + Qz_.transpose());
  const auto n = static_cast<std::size_t>(max_samples);
  omega_sq_.resize(n + 1);
  stages_.resize(n);
  riccati_.resize(n + 1);
  xs_.resize(n + 1);
  ys_.resize(n + 1);
  ux_.resize(n);
  uy_.resize(n);
}

Eigen::Matrix3d LqsiController::stationaryRiccati(const LqsiParams& p, double omega_sq) {
  // Time-invariant LQSI problem (4-38): the cross-term LQ of the header with constant A, B.
  PendulumStage st;
  discretiseZoh(omega_sq, p.dt_s, st);
  Eigen::Matrix3d AI = st.A - Eigen::Matrix3d::Identity();
  Eigen::Matrix3d Qk = AI.transpose() * p.Qx * AI;
  Qk(2, 2) += p.Q;
  const Eigen::Vector3d Nk = AI.transpose() * p.Qx * st.B;
  const double Rk = st.B.dot(p.Qx * st.B) + p.R;
  return solveDare<3>(st.A, st.B, Qk, Nk, Rk).P;
}

void LqsiController::discretise(const ReferenceWindow& w) {
  const int n = n_;
  const double T = params_.dt_s;
  const double inv_T2 = 1.0 / (T * T);
  const double g = params_.gravity_mps2;
  const double* cz = w.cog_z_m.data();
  const double* pz = w.ground_z_m.data();
  // w_k^2 (4-10) with a_k = central second difference of c_z.
  auto accel = [&](int k) { return (cz[k + 1] - 2.0 * cz[k] + cz[k - 1]) * inv_T2; };
  const bool have_before = std::isfinite(w.cog_z_before_m);
  double a_first = 0.0;
  if (have_before) {
    a_first = (cz[1] - 2.0 * cz[0] + w.cog_z_before_m) * inv_T2;
  } else if (n >= 2) {
    a_first = accel(1);
  }
  for (int k = 0; k <= n; ++k) {
    const double h = cz[k] - pz[k];
    if (!(h > 0.0)) badSample("c_z - p_z must be positive and finite", k, h);
    double a;
    if (k == 0) {
      a = a_first;
    } else if (k < n) {
      a = accel(k);
    } else {
      a = n >= 2 ? accel(n - 1) : a_first;
    }
    omega_sq_[k] = (g + a) / h;
    if (!std::isfinite(omega_sq_[k])) badSample("w^2 is not finite", k, omega_sq_[k]);
  }
  if (params_.hold == Hold::zero_order) {
    for (int k = 0; k < n; ++k) stages_[k].tr = zohTransition(omega_sq_[k], T);
  } else {
    for (int k = 0; k < n; ++k) {
      stages_[k].tr = triangularTransition(omega_sq_[k], omega_sq_[k + 1], T);
    }
  }
  // S_inf at the final height: time-invariant problem with zero height change (section 4.4.1).
  const Eigen::Matrix3d P = zToX();
  const Eigen::Matrix3d Sz = P.transpose() * stationaryRiccati(params_, g / (cz[n] - pz[n])) * P;
  riccati_[n] = {Sz(0, 0), 0.5 * (Sz(0, 1) + Sz(1, 0)), 0.5 * (Sz(0, 2) + Sz(2, 0)), Sz(1, 1),
                 0.5 * (Sz(1, 2) + Sz(2, 1)), Sz(2, 2)};
}

void LqsiController::backwardPass(const ReferenceWindow& w) {
  const int n = n_;
  const double T = params_.dt_s;
  const double Q = params_.Q;
  const double R = params_.R;
  const double q11 = Qz_(0, 0), q12 = Qz_(0, 1), q13 = Qz_(0, 2);
  const double q22 = Qz_(1, 1), q23 = Qz_(1, 2), q33 = Qz_(2, 2);
  const double* rx = w.zmp_x_m.data();
  const double* ry = w.zmp_y_m.data();
  SymmetricZ S = riccati_[n];
  // v_n = C^T Q r_n (B-6)
  double vx1 = 0.0, vx2 = 0.0, vx3 = Q * rx[n];
  double vy1 = 0.0, vy2 = 0.0, vy3 = Q * ry[n];
  for (int k = n - 1; k >= 0; --k) {
    Stage& st = stages_[k];
    // Phi = I + F, F = [[f11, b], [c, f22]]
    const double f11 = st.tr.phi11_minus_1, b = st.tr.phi12, c = st.tr.phi21;
    const double f22 = st.tr.phi22_minus_1;
    const double a = 1.0 + f11, d = 1.0 + f22;
    const double b1 = -b, b2 = -f22, b3 = T;  // B in z
    // Qx B and S B
    const double qb1 = q11 * b1 + q12 * b2 + q13 * b3;
    const double qb2 = q12 * b1 + q22 * b2 + q23 * b3;
    const double qb3 = q13 * b1 + q23 * b2 + q33 * b3;
    const double sb1 = S.s11 * b1 + S.s12 * b2 + S.s13 * b3;
    const double sb2 = S.s12 * b1 + S.s22 * b2 + S.s23 * b3;
    const double sb3 = S.s13 * b1 + S.s23 * b2 + S.s33 * b3;
    // G = Rk + B^T S B, Rk = B^T Qx B + R
    const double G = R + b1 * (qb1 + sb1) + b2 * (qb2 + sb2) + b3 * (qb3 + sb3);
    const double ig = 1.0 / G;
    // H = Nk + A^T S B, Nk = (A - I)^T Qx B; K = H^T / G (4-26)
    const double h1 = f11 * qb1 + c * qb2 + a * sb1 + c * sb2;
    const double h2 = b * qb1 + f22 * qb2 + b * sb1 + d * sb2;
    const double h3 = sb3;
    // (A-I)^T Qx (A-I): upper 2x2 F^T Qx11 F
    const double m11 = q11 * f11 + q12 * c, m12 = q11 * b + q12 * f22;
    const double m21 = q12 * f11 + q22 * c, m22 = q12 * b + q22 * f22;
    const double t11 = f11 * m11 + c * m21, t12 = f11 * m12 + c * m22, t22 = b * m12 + f22 * m22;
    // A^T S A: Phi^T S11 Phi, Phi^T s_13, s33
    const double n11 = S.s11 * a + S.s12 * c, n12 = S.s11 * b + S.s12 * d;
    const double n21 = S.s12 * a + S.s22 * c, n22 = S.s12 * b + S.s22 * d;
    const double u11 = a * n11 + c * n21, u12 = a * n12 + c * n22, u22 = b * n12 + d * n22;
    const double w1 = a * S.s13 + c * S.s23, w2 = b * S.s13 + d * S.s23;
    const double k1 = ig * h1, k2 = ig * h2, k3 = ig * h3;
    // S_k = Qk + A^T S A - K^T G K (4-32), Qk = (A-I)^T Qx (A-I) + C^T Q C
    S.s11 = t11 + u11 - k1 * h1;
    S.s12 = t12 + u12 - k1 * h2;
    S.s22 = t22 + u22 - k2 * h2;
    S.s13 = w1 - k1 * h3;
    S.s23 = w2 - k2 * h3;
    S.s33 = S.s33 + Q - k3 * h3;
    riccati_[k] = S;
    st.k1 = k1;
    st.k2 = k2;
    st.k3 = k3;
    st.inv_g = ig;
    // feed-forward Kv_k v_{k+1} = B^T v / G (4-27), then
    // v_k = C^T Q r_k + (A - B K)^T v_{k+1} = A^T v - K^T (B^T v) + C^T Q r_k (4-33)
    const double bvx = b1 * vx1 + b2 * vx2 + b3 * vx3;
    const double bvy = b1 * vy1 + b2 * vy2 + b3 * vy3;
    st.ffx = ig * bvx;
    st.ffy = ig * bvy;
    const double nx1 = a * vx1 + c * vx2 - k1 * bvx;
    const double nx2 = b * vx1 + d * vx2 - k2 * bvx;
    vx3 = vx3 - k3 * bvx + Q * rx[k];
    vx1 = nx1;
    vx2 = nx2;
    const double ny1 = a * vy1 + c * vy2 - k1 * bvy;
    const double ny2 = b * vy1 + d * vy2 - k2 * bvy;
    vy3 = vy3 - k3 * bvy + Q * ry[k];
    vy1 = ny1;
    vy2 = ny2;
  }
}

void LqsiController::forwardPass(const Eigen::Vector3d& x0, const Eigen::Vector3d& y0) {
  const double T = params_.dt_s;
  // z = [c - p, c_dot, p]
  double xd = x0(0) - x0(2), xv = x0(1), xp = x0(2);
  double yd = y0(0) - y0(2), yv = y0(1), yp = y0(2);
  xs_[0] = x0;
  ys_[0] = y0;
  for (int k = 0; k < n_; ++k) {
    const Stage& st = stages_[k];
    const double a = 1.0 + st.tr.phi11_minus_1, b = st.tr.phi12, c = st.tr.phi21;
    const double d = 1.0 + st.tr.phi22_minus_1;
    const double b1 = -b, b2 = -st.tr.phi22_minus_1;
    // u_k = -K_k x_k + Kv_k v_{k+1} (4-25)
    const double ux = st.ffx - (st.k1 * xd + st.k2 * xv + st.k3 * xp);
    const double uy = st.ffy - (st.k1 * yd + st.k2 * yv + st.k3 * yp);
    const double xd1 = a * xd + b * xv + b1 * ux;
    const double xv1 = c * xd + d * xv + b2 * ux;
    xp += T * ux;
    xd = xd1;
    xv = xv1;
    const double yd1 = a * yd + b * yv + b1 * uy;
    const double yv1 = c * yd + d * yv + b2 * uy;
    yp += T * uy;
    yd = yd1;
    yv = yv1;
    ux_[k] = ux;
    uy_[k] = uy;
    xs_[k + 1] = Eigen::Vector3d(xd + xp, xv, xp);
    ys_[k + 1] = Eigen::Vector3d(yd + yp, yv, yp);
  }
}

void LqsiController::plan(const Eigen::Vector3d& x0, const Eigen::Vector3d& y0,
                          const ReferenceWindow& w) {
  const std::size_t len = w.cog_z_m.size();
  if (len < 2 || w.zmp_x_m.size() != len || w.zmp_y_m.size() != len ||
      w.ground_z_m.size() != len) {
    throw std::invalid_argument(
        "LqsiController::plan: the window's zmp_x, zmp_y, cog_z and ground_z must all have the "
        "same length >= 2 (cog_z has " + std::to_string(len) + ")");
  }
  const int n = static_cast<int>(len) - 1;
  if (n > max_n_) {
    throw std::invalid_argument("LqsiController::plan: window of " + std::to_string(n) +
                                " samples exceeds max_samples " + std::to_string(max_n_));
  }
  n_ = n;
  discretise(w);
  backwardPass(w);
  forwardPass(x0, y0);
}

LqsiController::AxisStates LqsiController::replanAndAdvance(const Eigen::Vector3d& x_now,
                                                            const Eigen::Vector3d& y_now,
                                                            const ReferenceWindow& w) {
  plan(x_now, y_now, w);
  return {xs_[1], ys_[1]};
}

PendulumStage LqsiController::stage(int k) const {
  PendulumStage st;
  toStage(stages_[k].tr, params_.dt_s, st);
  return st;
}

Eigen::RowVector3d LqsiController::feedbackGain(int k) const {
  // K_x = K_z P^-1, P^-1 = [[1,0,-1],[0,1,0],[0,0,1]]
  const Stage& st = stages_[k];
  return Eigen::RowVector3d(st.k1, st.k2, st.k3 - st.k1);
}

Eigen::RowVector3d LqsiController::feedforwardGain(int k) const {
  // Kv = G^-1 B^T (x coordinates)
  const Stage& st = stages_[k];
  return st.inv_g * Eigen::RowVector3d(st.tr.t_minus_phi12, -st.tr.phi22_minus_1, params_.dt_s);
}

Eigen::Matrix3d LqsiController::riccati(int k) const {
  const SymmetricZ& s = riccati_[k];
  Eigen::Matrix3d Sz;
  Sz << s.s11, s.s12, s.s13, s.s12, s.s22, s.s23, s.s13, s.s23, s.s33;
  Eigen::Matrix3d Pinv = Eigen::Matrix3d::Identity();
  Pinv(0, 2) = -1.0;
  return Pinv.transpose() * Sz * Pinv;
}

void LqsiController::previewGains(int k, std::span<double> f) const {
  const int m = static_cast<int>(f.size());
  if (k < 0 || k + m > n_) {
    throw std::invalid_argument("LqsiController::previewGains: stage " + std::to_string(k) +
                                " with " + std::to_string(m) + " gains exceeds the horizon " +
                                std::to_string(n_));
  }
  // (4-40), (4-41): f_j = Kv_k L_{k+1} ... L_{k+j-1} C^T Q, L_i = (A_i - B_i K_i)^T.
  Eigen::Vector3d rho = feedforwardGain(k).transpose();
  for (int j = 1; j <= m; ++j) {
    f[j - 1] = params_.Q * rho(2);
    if (j == m) break;
    const int i = k + j;
    const PendulumStage st = stage(i);
    const Eigen::Matrix3d Acl = st.A - st.B * feedbackGain(i);
    rho = Acl * rho;  // rho^T <- rho^T (A_i - B_i K_i)^T
  }
}

}  // namespace walk::lqsi
