// Conventional (4-42..4-48) and modified (4-50..4-53) optimal tracking controllers.
#include "walk/lqsi/optimal_tracking.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace walk::lqsi {

std::vector<double> omegaSquaredSamples(std::span<const double> cz, std::span<const double> pz,
                                        double dt_s, double g) {
  const std::size_t len = cz.size();
  if (len < 3 || pz.size() != len) {
    throw std::invalid_argument("omegaSquaredSamples: need >= 3 samples of cog_z and ground_z "
                                "of equal length");
  }
  std::vector<double> a(len);
  for (std::size_t k = 1; k + 1 < len; ++k) {
    a[k] = (cz[k + 1] - 2.0 * cz[k] + cz[k - 1]) / (dt_s * dt_s);
  }
  a[0] = a[1];
  a[len - 1] = a[len - 2];
  std::vector<double> w2(len);
  for (std::size_t k = 0; k < len; ++k) {
    const double h = cz[k] - pz[k];
    if (!(h > 0.0)) {
      throw std::invalid_argument("sample " + std::to_string(k) + ": c_z - p_z = " +
                                  std::to_string(h) + " must be positive");
    }
    w2[k] = omegaSquared(cz[k], pz[k], a[k], g);
  }
  return w2;
}

TrackingSolution solveOptimalTracking(const OptimalTrackingParams& p, const Eigen::Vector3d& x0,
                                      const Eigen::Vector3d& y0, std::span<const double> rx,
                                      std::span<const double> ry, std::span<const double> cz,
                                      std::span<const double> pz) {
  const std::size_t len = cz.size();
  if (rx.size() != len || ry.size() != len) {
    throw std::invalid_argument("solveOptimalTracking: references and heights differ in length");
  }
  const std::vector<double> w2 = omegaSquaredSamples(cz, pz, p.dt_s, p.gravity_mps2);
  const std::size_t N = len - 1;
  std::vector<PendulumStage> stages(N);
  for (std::size_t k = 0; k < N; ++k) {
    if (p.hold == Hold::zero_order) {
      discretiseZoh(w2[k], p.dt_s, stages[k]);
    } else {
      discretiseTriangular(w2[k], w2[k + 1], p.dt_s, stages[k]);
    }
  }
  std::vector<Eigen::RowVector3d> K(N);
  std::vector<double> ffx(N), ffy(N);
  // S_N = C^T Q_N C (+ Qx for the modified controller), v_N = C^T Q_N r_N
  Eigen::Matrix3d S = p.Qx;
  S(2, 2) += p.Q_N;
  Eigen::Vector3d vx(0.0, 0.0, p.Q_N * rx[N]);
  Eigen::Vector3d vy(0.0, 0.0, p.Q_N * ry[N]);
  for (std::size_t kk = N; kk-- > 0;) {
    const Eigen::Matrix3d& A = stages[kk].A;
    const Eigen::Vector3d& B = stages[kk].B;
    const Eigen::Vector3d SB = S * B;
    const double inv = 1.0 / (B.dot(SB) + p.R);
    K[kk] = inv * (SB.transpose() * A);               // (4-45)
    ffx[kk] = inv * B.dot(vx);                        // Kv_k v_{k+1} (4-46)
    ffy[kk] = inv * B.dot(vy);
    const Eigen::Matrix3d Acl = A - B * K[kk];
    Eigen::Matrix3d Sk = A.transpose() * S * Acl + p.Qx;  // (4-47) / (4-52)
    Sk(2, 2) += p.Q;
    S = 0.5 * (Sk + Sk.transpose());
    vx = Acl.transpose() * vx;                        // (4-48)
    vy = Acl.transpose() * vy;
    vx(2) += p.Q * rx[kk];
    vy(2) += p.Q * ry[kk];
  }
  TrackingSolution sol;
  sol.x.resize(len);
  sol.y.resize(len);
  sol.ux.resize(N);
  sol.uy.resize(N);
  sol.x[0] = x0;
  sol.y[0] = y0;
  for (std::size_t k = 0; k < N; ++k) {
    sol.ux[k] = ffx[k] - K[k].dot(sol.x[k]);  // (4-44)
    sol.uy[k] = ffy[k] - K[k].dot(sol.y[k]);
    sol.x[k + 1] = stages[k].A * sol.x[k] + stages[k].B * sol.ux[k];
    sol.y[k + 1] = stages[k].A * sol.y[k] + stages[k].B * sol.uy[k];
  }
  return sol;
}

}  // namespace walk::lqsi
