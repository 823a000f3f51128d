// Kajita 2003 cart-table preview servo (the constant-height baseline of section 4.3).
#include "walk/lqsi/preview_control.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "walk/lqsi/riccati.hpp"

namespace walk::lqsi {

PreviewController::PreviewController(const PreviewParams& p) : params_(p) {
  if (!(p.dt_s > 0.0) || !(p.cog_height_m > 0.0) || !(p.R > 0.0) || !(p.preview_s > 0.0)) {
    throw std::invalid_argument("PreviewController: need dt_s, cog_height_m, R, preview_s > 0");
  }
  const double T = p.dt_s;
  A_ << 1.0, T, T * T / 2.0, 0.0, 1.0, T, 0.0, 0.0, 1.0;
  b_ << T * T * T / 6.0, T * T / 2.0, T;
  c_ << 1.0, 0.0, -p.cog_height_m / p.gravity_mps2;

  // Error-integrating system on [e_k, dx_k]: (Katayama et al. 1985, used by Kajita 2003)
  //   At = [[1, cA], [0, A]], Bt = [cb; b], It = [1; 0], Ft = [cA; A], Qt = diag(Qe, Qx I).
  using Mat4 = Eigen::Matrix4d;
  using Vec4 = Eigen::Vector4d;
  Mat4 At = Mat4::Zero();
  At(0, 0) = 1.0;
  At.block<1, 3>(0, 1) = c_ * A_;
  At.block<3, 3>(1, 1) = A_;
  Vec4 Bt;
  Bt(0) = c_.dot(b_);
  Bt.tail<3>() = b_;
  Vec4 It = Vec4::Zero();
  It(0) = 1.0;
  Eigen::Matrix<double, 4, 3> Ft;
  Ft.row(0) = c_ * A_;
  Ft.bottomRows<3>() = A_;
  Mat4 Qt = Mat4::Zero();
  Qt(0, 0) = p.Qe;
  Qt.block<3, 3>(1, 1) = p.Qx * Eigen::Matrix3d::Identity();

  const Mat4 P = solveDare<4>(At, Bt, Qt, Vec4::Zero(), p.R).P;
  const double inv = 1.0 / (p.R + Bt.dot(P * Bt));
  Gi_ = inv * Bt.dot(P * It);
  Gx_ = inv * (Bt.transpose() * P * Ft);
  const Mat4 Ac = At - Bt * (inv * (Bt.transpose() * P * At));
  const int NL = static_cast<int>(std::lround(p.preview_s / T));
  Gp_.resize(static_cast<std::size_t>(NL));
  Vec4 X = -Ac.transpose() * P * It;
  Gp_[0] = -Gi_;
  for (int j = 1; j < NL; ++j) {
    Gp_[static_cast<std::size_t>(j)] = inv * Bt.dot(X);
    X = Ac.transpose() * X;
  }
}

double PreviewController::step(PreviewAxisState& s, std::span<const double> ref) const {
  const std::size_t NL = Gp_.size();
  if (ref.size() < NL + 1) {
    throw std::invalid_argument("PreviewController::step: needs " + std::to_string(NL + 1) +
                                " reference samples, got " + std::to_string(ref.size()));
  }
  s.error_sum_m += c_.dot(s.x) - ref[0];
  double preview = 0.0;
  const double* r = ref.data() + 1;
  for (std::size_t j = 0; j < NL; ++j) preview += Gp_[j] * r[j];
  const double u = -Gi_ * s.error_sum_m - Gx_.dot(s.x) - preview;
  s.x = A_ * s.x + b_ * u;
  return u;
}

}  // namespace walk::lqsi
