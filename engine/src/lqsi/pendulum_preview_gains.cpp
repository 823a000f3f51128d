// Section 4.3 preview gains (4-17..4-20) on the pendulum model at constant height.
#include "walk/lqsi/pendulum_preview_gains.hpp"

#include "walk/lqsi/pendulum_discretisation.hpp"
#include "walk/lqsi/riccati.hpp"

namespace walk::lqsi {

PendulumPreviewGains pendulumPreviewGains(double omega_sq, double dt_s, double Q, double R,
                                          int count) {
  PendulumStage st;
  discretiseZoh(omega_sq, dt_s, st);
  Eigen::Matrix3d CQC = Eigen::Matrix3d::Zero();
  CQC(2, 2) = Q;
  PendulumPreviewGains out;
  out.P = solveDare<3>(st.A, st.B, CQC, Eigen::Vector3d::Zero(), R).P;  // (4-20)
  const double inv = 1.0 / (R + st.B.dot(out.P * st.B));
  out.K = inv * (st.B.transpose() * out.P * st.A);  // (4-18)
  const Eigen::Matrix3d Acl_T = (st.A - st.B * out.K).transpose();
  Eigen::Vector3d w(0.0, 0.0, Q);  // ((A0 - B0 K)^T)^(i-1) C^T Q
  out.f.resize(static_cast<std::size_t>(count));
  for (int i = 0; i < count; ++i) {
    out.f[static_cast<std::size_t>(i)] = inv * st.B.dot(w);  // (4-19)
    w = Acl_T * w;
  }
  return out;
}

}  // namespace walk::lqsi
