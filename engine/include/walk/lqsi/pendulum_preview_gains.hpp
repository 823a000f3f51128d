// Preview gains of section 4.3 (4-17..4-20) on the LQSI state model at constant height:
// state [c, c_dot, p], input p_dot, A0, B0 = ZOH matrices (4-12) at w^2 = g / z_c (4-15),
// cost sum Q (p_ref - p)^2 + R u^2 (4-16):
//     u_k = -K x_k + sum_i f_i p_ref_{k+i}                                        (4-17)
//     K   = (R + B0^T P B0)^-1 B0^T P A0                                          (4-18)
//     f_i = (R + B0^T P B0)^-1 B0^T ((A0 - B0 K)^T)^(i-1) C^T Q                   (4-19)
// P from (4-20). This is what the LQSI preview gains reduce to for constant height and
// Qx << Q (section 4.4.3); the tracking baseline itself is the cart-table servo (preview_control).
#pragma once

#include <Eigen/Core>
#include <vector>

namespace walk::lqsi {

struct PendulumPreviewGains {
  Eigen::Matrix3d P;        // (4-20)
  Eigen::RowVector3d K;     // (4-18)
  std::vector<double> f;    // f_1..f_count (4-19)
};

PendulumPreviewGains pendulumPreviewGains(double omega_sq_per_s2, double dt_s, double Q, double R,
                                          int count);

}  // namespace walk::lqsi
