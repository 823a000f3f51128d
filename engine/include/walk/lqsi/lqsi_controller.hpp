// LQSI (linear quadratic state-incremental) pattern generator, chapter 4, in the corrected form
// of NOTES.md. Per horizontal axis, state x = [c, c_dot, p], input u = p_dot, samples k = 0..n:
//
//   J = 1/2 sum_{k<n} [ (x_{k+1}-x_k)^T Qx (x_{k+1}-x_k) + Q (p_k - r_k)^2 + R u_k^2 ]
//       + 1/2 x_n^T S_inf x_n - (C^T Q r_n)^T x_n                                   (4-36, B-6)
//
// with x_{k+1} = A_k x_k + B_k u_k from the varying-height pendulum (4-12) and S_inf the
// solution of the time-invariant LQSI Riccati equation (4-38) at the final sample's height
// (w^2 = g / (c_z,n - p_z,n): the height change is zero in the far future, section 4.4.1).
// w_k^2 = (g + a_k)/(c_z,k - p_z,k), a_k the second central difference of c_z (a_0 = a_1,
// a_n = a_{n-1} unless the sample before the window is given).
//
// Since x_{k+1} - x_k = (A_k - I) x_k + B_k u_k this is LQ tracking with a cross term:
//   Qk = (A_k-I)^T Qx (A_k-I) + C^T Q C,  Nk = (A_k-I)^T Qx B_k,  Rk = B_k^T Qx B_k + R
//   G  = Rk + B^T S_{k+1} B,   K_k = G^-1 (Nk^T + B^T S_{k+1} A)   (feedback, 4-26)
//   Kv_k = G^-1 B^T                                                 (feed-forward, 4-27)
//   S_k = Qk + A^T S_{k+1} A - K_k^T G K_k                          (4-32)
//   v_k = C^T Q r_k + (A - B K_k)^T v_{k+1}                         (4-33)
//   u_k = -K_k x_k + Kv_k v_{k+1}                                   (4-25)
// Both axes share A_k, B_k and therefore one gain recursion; only v differs.
//
// Real-time use (receding horizon): plan() re-plans gains and both axes' trajectories for a
// reference window starting at the current state; replanAndAdvance() returns the planned state
// one sample ahead. All storage is sized at construction: a re-plan does not allocate.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <span>
#include <vector>

#include "walk/lqsi/pendulum_discretisation.hpp"

namespace walk::lqsi {

struct LqsiParams {
  double dt_s = 0.005;
  Eigen::Matrix3d Qx = Eigen::Vector3d(10.0, 0.0, 1.0).asDiagonal();  // (4-22)
  double Q = 1e6;
  double R = 1e-3;
  Hold hold = Hold::zero_order;
  double gravity_mps2 = kGravity_mps2;
};

// A reference window of n+1 samples (k = 0..n), all spans of the same length >= 2.
struct ReferenceWindow {
  std::span<const double> zmp_x_m, zmp_y_m;   // r_k per axis
  std::span<const double> cog_z_m;            // c_z,k
  std::span<const double> ground_z_m;         // p_z,k (ZMP height = ground height)
  // c_z one sample before the window, if known (then a_0 is a central difference too).
  double cog_z_before_m = std::numeric_limits<double>::quiet_NaN();
};

class LqsiController {
 public:
  // max_samples: the largest n (inputs per window) that plan() will be given.
  LqsiController(const LqsiParams& params, int max_samples);

  // Plans gains and both axes' trajectories over the window, starting from x0 (x axis) and
  // y0 (y axis), each [c, c_dot, p]. Throws std::invalid_argument naming the sample when the
  // window is malformed or c_z <= p_z.
  void plan(const Eigen::Vector3d& x0, const Eigen::Vector3d& y0, const ReferenceWindow& window);

  struct AxisStates {
    Eigen::Vector3d x, y;
  };
  // Receding horizon: plan() from the current states, then return the planned state at k = 1.
  AxisStates replanAndAdvance(const Eigen::Vector3d& x_now, const Eigen::Vector3d& y_now,
                              const ReferenceWindow& window);

  // Results of the last plan(); k in [0, samples()] for states, [0, samples()) for the rest.
  // Gains and Riccati matrices are returned in the state coordinates [c, c_dot, p].
  int samples() const { return n_; }
  int maxSamples() const { return max_n_; }
  const LqsiParams& params() const { return params_; }
  const Eigen::Vector3d& stateX(int k) const { return xs_[k]; }
  const Eigen::Vector3d& stateY(int k) const { return ys_[k]; }
  double inputX(int k) const { return ux_[k]; }
  double inputY(int k) const { return uy_[k]; }
  double omegaSquared(int k) const { return omega_sq_[k]; }  // w_k^2, k in [0, samples()]
  PendulumStage stage(int k) const;                            // A_k, B_k
  Eigen::RowVector3d feedbackGain(int k) const;                // K_k
  Eigen::RowVector3d feedforwardGain(int k) const;             // Kv_k
  Eigen::Matrix3d riccati(int k) const;                        // S_k, k <= n
  Eigen::Matrix3d terminalRiccati() const { return riccati(n_); }  // S_inf
  // Feed-forward inputs Kv_k v_{k+1} of each axis.
  double feedforwardX(int k) const { return stages_[k].ffx; }
  double feedforwardY(int k) const { return stages_[k].ffy; }

  // Preview gains (4-39..4-41) of stage k: f[j-1] multiplies r_{k+j}, j = 1..f.size(), in
  // u_k = -K_k x_k + sum_j f_j r_{k+j} (+ the tail through v beyond the window).
  // Needs k + f.size() <= samples().
  void previewGains(int k, std::span<double> f) const;

  // Terminal weight S_inf of the time-invariant problem with w^2 = omega_sq (4-38).
  static Eigen::Matrix3d stationaryRiccati(const LqsiParams& params, double omega_sq_per_s2);

 private:
  // The recursion runs in the coordinates z = [c - p, c_dot, p] (x = P z, P = [[1,0,1],[0,1,0],
  // [0,0,1]]), where A_k = blockdiag(Phi_k, 1) and B_k = [-phi12, 1 - phi22, T]: the same
  // problem with Qx -> P^T Qx P (C P = C, so Q, r and v are unchanged), written out on scalars.
  struct Stage {
    PendulumTransition tr;
    double k1, k2, k3;  // K_k in z coordinates
    double inv_g;       // 1 / (Rk + B^T S_{k+1} B)
    double ffx, ffy;    // Kv_k v_{k+1} per axis
  };
  struct SymmetricZ {   // S_k in z coordinates
    double s11, s12, s13, s22, s23, s33;
  };
  void discretise(const ReferenceWindow& window);
  void backwardPass(const ReferenceWindow& window);
  void forwardPass(const Eigen::Vector3d& x0, const Eigen::Vector3d& y0);

  LqsiParams params_;
  Eigen::Matrix3d Qz_;                   // P^T Qx P
  int max_n_;
  int n_ = 0;
  std::vector<double> omega_sq_;         // n+1
  std::vector<Stage> stages_;            // n
  std::vector<SymmetricZ> riccati_;      // n+1
  std::vector<Eigen::Vector3d> xs_, ys_;  // n+1
  std::vector<double> ux_, uy_;          // n
};

}  // namespace walk::lqsi
