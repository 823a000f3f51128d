// Baselines of section 4.5.1 on the same varying-height pendulum model as LQSI:
//
// conventional optimal tracking (4-42..4-48):
//   J = 1/2 (C x_N - r_N)^T Q_N (C x_N - r_N) + 1/2 sum_{k<N} [Q (C x_k - r_k)^2 + R u_k^2]
//   K_k = (B^T S_{k+1} B + R)^-1 B^T S_{k+1} A,   Kv_k = (B^T S_{k+1} B + R)^-1 B^T
//   S_k = A^T S_{k+1} (A - B K_k) + C^T Q C,      S_N = C^T Q_N C
//   v_k = (A - B K_k)^T v_{k+1} + C^T Q r_k,      v_N = C^T Q_N r_N
//   u_k = -K_k x_k + Kv_k v_{k+1}
// The COG does not enter the cost, its unstable mode is unobservable and the COG diverges
// (Fig. 4-13).
//
// modified optimal tracking (4-50..4-53): a state cost x^T Qx x is added,
//   S_k = A^T S_{k+1} (A - B K_k) + C^T Q C + Qx,  S_N = C^T Q_N C + Qx,
// with Qx = diag(0, 0.001, 0) (4-53); it stays bounded (Fig. 4-14).
//
// Offline, whole horizon at once (not a real-time path: storage is allocated per solve).
#pragma once

#include <Eigen/Core>
#include <span>
#include <vector>

#include "walk/lqsi/pendulum_discretisation.hpp"

namespace walk::lqsi {

struct OptimalTrackingParams {
  double dt_s = 0.005;
  Eigen::Matrix3d Qx = Eigen::Matrix3d::Zero();  // zero: conventional; (4-53): modified
  double Q = 1e6;
  double Q_N = 1e6;
  double R = 1e-3;
  Hold hold = Hold::zero_order;
  double gravity_mps2 = kGravity_mps2;

  static OptimalTrackingParams conventional() { return {}; }
  static OptimalTrackingParams modified() {
    OptimalTrackingParams p;
    p.Qx = Eigen::Vector3d(0.0, 0.001, 0.0).asDiagonal();  // (4-53)
    return p;
  }
};

struct TrackingSolution {
  std::vector<Eigen::Vector3d> x, y;  // states k = 0..N per axis, [c, c_dot, p]
  std::vector<double> ux, uy;         // inputs k = 0..N-1
};

// Per-sample heights as for LQSI (cog_z, ground_z of the same length as the references);
// both axes share the gain recursion.
TrackingSolution solveOptimalTracking(const OptimalTrackingParams& params,
                                      const Eigen::Vector3d& x0, const Eigen::Vector3d& y0,
                                      std::span<const double> zmp_x_m,
                                      std::span<const double> zmp_y_m,
                                      std::span<const double> cog_z_m,
                                      std::span<const double> ground_z_m);

// w_k^2 of every sample (4-10) with a_k the central second difference of c_z (a_0 = a_1,
// a_N = a_{N-1}); shared by the offline solvers. Throws naming the sample when c_z <= p_z.
std::vector<double> omegaSquaredSamples(std::span<const double> cog_z_m,
                                        std::span<const double> ground_z_m, double dt_s,
                                        double gravity_mps2 = kGravity_mps2);

}  // namespace walk::lqsi
