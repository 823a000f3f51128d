// ZOH (4-12) and triangular-hold discretisation of the varying-height pendulum.
#include "walk/lqsi/pendulum_discretisation.hpp"

#include <cmath>

namespace walk::lqsi {

PendulumSeries pendulumSeries(double mu) {
  PendulumSeries f;
  if (std::abs(mu) <= 0.01) {
    // |mu| <= 0.01 (w T <= 0.1, every walking case at T = 5 ms): six terms suffice, the first
    // omitted one is below 0.01^6 / 14! ~ 1e-23.
    const double c1 = 1.0 / 2 + mu * (1.0 / 24 + mu * (1.0 / 720 + mu * (1.0 / 40320 +
                      mu * (1.0 / 3628800 + mu * (1.0 / 479001600.0)))));
    const double s1 = 1.0 / 6 + mu * (1.0 / 120 + mu * (1.0 / 5040 + mu * (1.0 / 362880 +
                      mu * (1.0 / 39916800 + mu * (1.0 / 6227020800.0)))));
    f.c1 = c1;
    f.s1 = s1;
    f.c0 = 1.0 + mu * c1;
    f.s0 = 1.0 + mu * s1;
  } else if (std::abs(mu) <= 1.0) {
    // Horner on the Taylor series; the first omitted term is below 1/20! ~ 4e-19 (relative).
    // c1 = sum mu^n/(2n+2)!, s1 = sum mu^n/(2n+3)!, c0 = 1 + mu c1, s0 = 1 + mu s1.
    constexpr double kC1[] = {1.0 / 2, 1.0 / 24, 1.0 / 720, 1.0 / 40320, 1.0 / 3628800,
                              1.0 / 479001600, 1.0 / 87178291200.0, 1.0 / 20922789888000.0,
                              1.0 / 6402373705728000.0};
    constexpr double kS1[] = {1.0 / 6, 1.0 / 120, 1.0 / 5040, 1.0 / 362880, 1.0 / 39916800,
                              1.0 / 6227020800.0, 1.0 / 1307674368000.0,
                              1.0 / 355687428096000.0, 1.0 / 121645100408832000.0};
    double c1 = kC1[8];
    double s1 = kS1[8];
    for (int i = 7; i >= 0; --i) {
      c1 = c1 * mu + kC1[i];
      s1 = s1 * mu + kS1[i];
    }
    f.c1 = c1;
    f.s1 = s1;
    f.c0 = 1.0 + mu * c1;
    f.s0 = 1.0 + mu * s1;
  } else if (mu > 0.0) {
    const double r = std::sqrt(mu);
    f.c0 = std::cosh(r);
    f.s0 = std::sinh(r) / r;
    f.c1 = (f.c0 - 1.0) / mu;
    f.s1 = (f.s0 - 1.0) / mu;
  } else {
    const double r = std::sqrt(-mu);
    f.c0 = std::cos(r);
    f.s0 = std::sin(r) / r;
    f.c1 = (f.c0 - 1.0) / mu;
    f.s1 = (f.s0 - 1.0) / mu;
  }
  return f;
}

void toStage(const PendulumTransition& tr, double dt_s, PendulumStage& stage) {
  // A = [[phi11, phi12, 1 - phi11], [phi21, phi22, -phi21], [0, 0, 1]] (4-12 for ZOH),
  // B = [T - phi12, 1 - phi22, T]^T, from c = d + p, p(t) = p_k + u t, c_dot = d_dot + u.
  stage.A << 1.0 + tr.phi11_minus_1, tr.phi12, -tr.phi11_minus_1,  //
      tr.phi21, 1.0 + tr.phi22_minus_1, -tr.phi21,                  //
      0.0, 0.0, 1.0;
  stage.B << tr.t_minus_phi12, -tr.phi22_minus_1, dt_s;
}

PendulumTransition zohTransition(double omega_sq_per_s2, double dt_s) {
  // (4-12): phi11 = phi22 = cosh(wT), phi12 = sinh(wT)/w, phi21 = w sinh(wT).
  const double mu = omega_sq_per_s2 * dt_s * dt_s;
  const PendulumSeries f = pendulumSeries(mu);
  PendulumTransition tr;
  tr.phi11_minus_1 = mu * f.c1;
  tr.phi22_minus_1 = tr.phi11_minus_1;
  tr.phi12 = dt_s * f.s0;
  tr.phi21 = omega_sq_per_s2 * dt_s * f.s0;
  tr.t_minus_phi12 = -dt_s * mu * f.s1;
  return tr;
}

PendulumTransition triangularTransition(double omega_sq_begin, double omega_sq_end, double dt_s) {
  // Fourth-order Magnus: Omega = T/2 (F_a + F_b) + sqrt(3)/12 T^2 [F_b, F_a], F = [[0,1],[w^2,0]]
  // at the Gauss points; this gives Omega = [[alpha, T], [T w2_mean, -alpha]] with
  // alpha = -(w2_end - w2_begin) T^2 / 12. Omega^2 = mu I, mu = alpha^2 + T^2 w2_mean, so
  // exp(Omega) = c0(mu) I + s0(mu) Omega.
  const double w2_mean = 0.5 * (omega_sq_begin + omega_sq_end);
  const double alpha = -(omega_sq_end - omega_sq_begin) * dt_s * dt_s / 12.0;
  const double mu = alpha * alpha + dt_s * dt_s * w2_mean;
  const PendulumSeries f = pendulumSeries(mu);
  PendulumTransition tr;
  tr.phi11_minus_1 = mu * f.c1 + alpha * f.s0;
  tr.phi22_minus_1 = mu * f.c1 - alpha * f.s0;
  tr.phi12 = dt_s * f.s0;
  tr.phi21 = dt_s * w2_mean * f.s0;
  tr.t_minus_phi12 = -dt_s * mu * f.s1;
  return tr;
}

void discretiseZoh(double omega_sq_per_s2, double dt_s, PendulumStage& stage) {
  toStage(zohTransition(omega_sq_per_s2, dt_s), dt_s, stage);
}

void discretiseTriangular(double omega_sq_begin, double omega_sq_end, double dt_s,
                          PendulumStage& stage) {
  toStage(triangularTransition(omega_sq_begin, omega_sq_end, dt_s), dt_s, stage);
}

}  // namespace walk::lqsi
