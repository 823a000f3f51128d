// ZOH (4-12) and triangular-hold discretisation against numerical integration of the
// continuous pendulum, including w^2 < 0 and w^2 -> 0.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "walk/lqsi/pendulum_discretisation.hpp"

using namespace walk::lqsi;

namespace {

// Integrates z = [c, c_dot, p] with u = 1 and the columns of the identity (RK4, fine steps) to
// get [A | B] of d/dt [c, c_dot, p] = [[0,1,0],[w2(t),0,-w2(t)],[0,0,0]] x + [0,0,1] u.
void integrate(const std::function<double(double)>& w2, double T, Eigen::Matrix3d& A,
               Eigen::Vector3d& B) {
  const int steps = 4000;
  const double h = T / steps;
  auto f = [&](double t, const Eigen::Vector3d& x, double u) {
    return Eigen::Vector3d(x(1), w2(t) * (x(0) - x(2)), u);
  };
  auto run = [&](Eigen::Vector3d x, double u) {
    double t = 0.0;
    for (int i = 0; i < steps; ++i) {
      const Eigen::Vector3d k1 = f(t, x, u);
      const Eigen::Vector3d k2 = f(t + h / 2, x + h / 2 * k1, u);
      const Eigen::Vector3d k3 = f(t + h / 2, x + h / 2 * k2, u);
      const Eigen::Vector3d k4 = f(t + h, x + h * k3, u);
      x += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
      t += h;
    }
    return x;
  };
  for (int j = 0; j < 3; ++j) A.col(j) = run(Eigen::Vector3d::Unit(j), 0.0);
  B = run(Eigen::Vector3d::Zero(), 1.0);
}

void expectStageNear(const PendulumStage& s, const Eigen::Matrix3d& A, const Eigen::Vector3d& B,
                     double tol) {
  EXPECT_LT((s.A - A).norm(), tol * (1.0 + A.norm())) << "A=\n" << s.A << "\nexpected\n" << A;
  EXPECT_LT((s.B - B).norm(), tol * B.norm()) << "B=" << s.B.transpose() << " expected "
                                              << B.transpose();
}

}  // namespace

TEST(PendulumDiscretisation, ZohMatchesIntegrationForPositiveNegativeAndZeroOmegaSquared) {
  for (double T : {0.005, 0.02, 0.3}) {
    for (double w2 : {49.05, 1000.0, -20.0, -500.0, 1e-9, 0.0}) {
      PendulumStage s;
      discretiseZoh(w2, T, s);
      Eigen::Matrix3d A;
      Eigen::Vector3d B;
      integrate([&](double) { return w2; }, T, A, B);
      SCOPED_TRACE("T=" + std::to_string(T) + " w2=" + std::to_string(w2));
      expectStageNear(s, A, B, 1e-10);
    }
  }
}

TEST(PendulumDiscretisation, ZohEqualsClosedForm412) {
  const double w2 = 9.81 / 0.2, T = 0.005, w = std::sqrt(w2);
  PendulumStage s;
  discretiseZoh(w2, T, s);
  Eigen::Matrix3d A;
  A << std::cosh(w * T), std::sinh(w * T) / w, 1 - std::cosh(w * T),  //
      w * std::sinh(w * T), std::cosh(w * T), -w * std::sinh(w * T),   //
      0, 0, 1;
  const Eigen::Vector3d B(T - std::sinh(w * T) / w, 1 - std::cosh(w * T), T);
  EXPECT_LT((s.A - A).norm(), 1e-14);
  EXPECT_LT((s.B - B).norm(), 1e-12 * B.norm());
  // w^2 < 0: cos/sin form
  const double nu = 30.0;
  discretiseZoh(-nu * nu, T, s);
  A << std::cos(nu * T), std::sin(nu * T) / nu, 1 - std::cos(nu * T),  //
      -nu * std::sin(nu * T), std::cos(nu * T), nu * std::sin(nu * T),  //
      0, 0, 1;
  EXPECT_LT((s.A - A).norm(), 1e-14);
  EXPECT_NEAR(s.B(0), T - std::sin(nu * T) / nu, 1e-15);
}

TEST(PendulumDiscretisation, SeriesAndClosedFormAgreeAtTheSwitch) {
  for (double mu : {1.0, -1.0}) {
    const PendulumSeries a = pendulumSeries(mu * (1 - 1e-12));
    const PendulumSeries b = pendulumSeries(mu * (1 + 1e-12));
    EXPECT_NEAR(a.c0, b.c0, 1e-11);
    EXPECT_NEAR(a.s0, b.s0, 1e-11);
    EXPECT_NEAR(a.c1, b.c1, 1e-11);
    EXPECT_NEAR(a.s1, b.s1, 1e-11);
  }
  // w^2 -> 0: double integrator with B = [T^2/2 * 0 ... ] limit, no blow-up
  PendulumStage s;
  discretiseZoh(1e-300, 0.005, s);
  EXPECT_TRUE(s.A.allFinite());
  EXPECT_DOUBLE_EQ(s.A(0, 1), 0.005);
  EXPECT_NEAR(s.B(0), 0.0, 1e-300);
  EXPECT_NEAR(s.B(1), 0.0, 1e-300);
}

TEST(PendulumDiscretisation, TriangularHoldMatchesIntegrationOfLinearOmegaSquared) {
  // w^2 ramps as during fast height changes: slope sigma [1/s^3] over one sample.
  for (auto [w0, sigma] : {std::pair{49.0, 2200.0}, std::pair{10.0, 5500.0},
                           std::pair{-30.0, 2500.0}}) {
    double err_prev = 0.0, zoh_prev = 0.0;
    for (double T : {0.02, 0.01, 0.005}) {
      const double w1 = w0 + sigma * T;
      PendulumStage s, z;
      discretiseTriangular(w0, w1, T, s);
      discretiseZoh(w0, T, z);
      Eigen::Matrix3d A;
      Eigen::Vector3d B;
      integrate([&](double t) { return w0 + sigma * t; }, T, A, B);
      const double err = (s.A - A).norm() + (s.B - B).norm() / T;
      const double zoh = (z.A - A).norm() + (z.B - B).norm() / T;
      SCOPED_TRACE("T=" + std::to_string(T) + " w2: " + std::to_string(w0) + " -> " +
                   std::to_string(w1));
      EXPECT_LT(err, 0.01 * zoh);  // far closer than ZOH
      if (err_prev > 0.0) {
        // fourth-order Magnus: local error O(T^5) (halving T divides it by ~32), ZOH O(T^2)
        EXPECT_LT(err, err_prev / 20.0);
        EXPECT_GT(zoh, zoh_prev / 5.0);
      }
      err_prev = err;
      zoh_prev = zoh;
    }
  }
  PendulumStage t, z;
  discretiseTriangular(49.05, 49.05, 0.005, t);
  discretiseZoh(49.05, 0.005, z);
  EXPECT_LT((t.A - z.A).norm(), 1e-15);
  EXPECT_LT((t.B - z.B).norm(), 1e-18);
}

TEST(PendulumDiscretisation, SeriesBranchesAgreeWithClosedForm) {
  for (double mu : {1e-6, 0.004, 0.0099, 0.0101, 0.5, 0.99, -0.0099, -0.0101, -0.7}) {
    const PendulumSeries f = pendulumSeries(mu);
    const double r = std::sqrt(std::abs(mu));
    const double c0 = mu > 0 ? std::cosh(r) : std::cos(r);
    const double s0 = mu > 0 ? std::sinh(r) / r : std::sin(r) / r;
    EXPECT_NEAR(f.c0, c0, 1e-15) << mu;
    EXPECT_NEAR(f.s0, s0, 1e-15) << mu;
    EXPECT_NEAR(f.c1, (c0 - 1.0) / mu, 1e-15 / std::abs(mu) + 1e-12) << mu;
    EXPECT_NEAR(f.s1, (s0 - 1.0) / mu, 1e-15 / std::abs(mu) + 1e-12) << mu;
  }
}
