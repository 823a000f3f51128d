// Discretisation of the varying-height inverted pendulum (4-3..4-14), per horizontal axis.
//
// State x = [c, c_dot, p] (COG, COG velocity, ZMP), input u = p_dot, output p = C x:
//     c_ddot = w^2 (c - p),   w^2(t) = (g + c_z_ddot(t)) / (c_z(t) - p_z(t))          (4-9, 4-10)
// Over one sample of length T the input u is held constant (zero-order hold on u). The two holds
// differ in how w^2 is held over the sample:
//   - zero-order hold (ZOH): w^2 = w_k^2 for the whole sample; exact matrices (4-12), B_k as in
//     NOTES.md. w^2 < 0 (c_z falling faster than g) gives the cos/sin form, w^2 -> 0 the
//     double-integrator limit; both come out of the same power series without division by w.
//   - triangular (first-order) hold, the improvement proposed in section 8 (Fig. 8-1): w^2(t)
//     varies linearly from w_k^2 to w_{k+1}^2 over the sample. The transition of the 2-state
//     subsystem d = c - p, d_ddot = w^2(t) d is taken from the fourth-order Magnus expansion
//     (two Gauss points), whose exponential has a closed form for 2x2 traceless matrices.
#pragma once

#include <Eigen/Core>

namespace walk::lqsi {

inline constexpr double kGravity_mps2 = 9.81;

enum class Hold { zero_order, triangular };

// One sample of the discrete model x_{k+1} = A x_k + B u_k (4-11).
struct PendulumStage {
  Eigen::Matrix3d A;
  Eigen::Vector3d B;
};

// w^2 = (g + c_z_ddot) / (c_z - p_z) (4-10). The caller guarantees c_z > p_z.
inline double omegaSquared(double cog_z_m, double ground_z_m, double cog_z_ddot_mps2,
                           double gravity_mps2 = kGravity_mps2) {
  return (gravity_mps2 + cog_z_ddot_mps2) / (cog_z_m - ground_z_m);
}

// The same model in compact form. With d = c - p the sample maps [d, c_dot] by a 2x2
// transition Phi (p moves by T u), and A_k, B_k follow from it:
//   A = [[phi11, phi12, 1 - phi11], [phi21, phi22, -phi21], [0, 0, 1]],
//   B = [T - phi12, 1 - phi22, T]^T.
// The diagonal is kept as phi - 1 and T - phi12 separately, computed without cancellation.
struct PendulumTransition {
  double phi11_minus_1, phi12, phi21, phi22_minus_1;
  double t_minus_phi12;  // T - phi12
};

PendulumTransition zohTransition(double omega_sq_per_s2, double dt_s);
PendulumTransition triangularTransition(double omega_sq_begin, double omega_sq_end, double dt_s);
void toStage(const PendulumTransition& tr, double dt_s, PendulumStage& stage);

// Exact ZOH matrices (4-12) for w^2 = omega_sq_per_s2 and sample time dt_s.
void discretiseZoh(double omega_sq_per_s2, double dt_s, PendulumStage& stage);

// Triangular hold: w^2 linear from omega_sq_begin to omega_sq_end over the sample.
// Equals discretiseZoh when both ends are equal.
void discretiseTriangular(double omega_sq_begin, double omega_sq_end, double dt_s,
                          PendulumStage& stage);

// The four entire functions behind both holds, of mu = w^2 T^2 (any sign):
//   c0 = cosh(sqrt mu),  s0 = sinh(sqrt mu)/sqrt mu,  c1 = (c0 - 1)/mu,  s1 = (s0 - 1)/mu.
// Evaluated by their Taylor series for |mu| <= 1 (no cancellation, no division by w) and
// in closed form (cosh/sinh or cos/sin) beyond.
struct PendulumSeries {
  double c0, s0, c1, s1;
};
PendulumSeries pendulumSeries(double mu);

}  // namespace walk::lqsi
