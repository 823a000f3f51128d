// The derivative of the cost with respect to c_z, piece by piece and through the whole chain,
// against central finite differences.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "cog_opt_test_helpers.hpp"
#include "walk/cog_opt/cz_pipeline.hpp"
#include "walk/cog_opt/lqsi_adjoint.hpp"
#include "walk/cog_opt/newton_euler_adjoint.hpp"
#include "walk/lqsi/lqsi_controller.hpp"
#include "test_models.hpp"

namespace walk::cog_opt {
namespace {

struct LqsiCase {
  std::vector<double> rx, ry, cz, pz;
};

LqsiCase lqsiCase(int n) {
  LqsiCase c;
  for (int k = 0; k <= n; ++k) {
    const double t = k * 0.005;
    c.rx.push_back(0.1 * std::tanh(t - 1.0));
    c.ry.push_back(0.05 * std::sin(3.0 * t));
    c.cz.push_back(0.6 + 0.02 * std::sin(2.0 * t) + 0.01 * std::cos(5.0 * t));
    c.pz.push_back(0.0);
  }
  return c;
}

TEST(LqsiAdjoint, SolvesTheSameProblemAsTheLqsiController) {
  const LqsiCase c = lqsiCase(600);
  lqsi::LqsiParams p;
  LqsiAdjoint a(p, 600);
  a.solve(c.rx, c.ry, c.cz, c.pz);
  lqsi::LqsiController ref(p, 600);
  ref.plan(Eigen::Vector3d(c.rx[0], 0, c.rx[0]), Eigen::Vector3d(c.ry[0], 0, c.ry[0]),
           lqsi::ReferenceWindow{c.rx, c.ry, c.cz, c.pz});
  for (int k = 0; k <= 600; k += 7) {
    EXPECT_NEAR((a.stateX(k) - ref.stateX(k)).norm(), 0.0, 1e-9) << k;
    EXPECT_NEAR((a.stateY(k) - ref.stateY(k)).norm(), 0.0, 1e-9) << k;
  }
}

// Worst relative error of LqsiAdjoint::gradient against central differences (Richardson-extrapolated,
// so the O(h^2) truncation of a single difference, ~1e-5 here because one sample of c_z moves the
// second difference a_k by h / T^2, does not mask a defect) at the given samples.
double lqsiGradientError(const LqsiCase& c, const std::vector<int>& samples, unsigned seed) {
  const int n = static_cast<int>(c.cz.size()) - 1;
  lqsi::LqsiParams p;
  LqsiAdjoint a(p, n);
  std::mt19937 rng(seed);
  std::normal_distribution<double> N01;
  std::vector<Eigen::Vector3d> gx(static_cast<std::size_t>(n + 1)), gy(gx.size());
  for (auto& v : gx) v = Eigen::Vector3d(N01(rng), N01(rng), N01(rng));
  for (auto& v : gy) v = Eigen::Vector3d(N01(rng), N01(rng), N01(rng));
  auto phi = [&](const std::vector<double>& cz) {
    a.solve(c.rx, c.ry, cz, c.pz);
    double s = 0.0;
    for (int k = 0; k <= n; ++k) s += gx[k].dot(a.stateX(k)) + gy[k].dot(a.stateY(k));
    return s;
  };
  auto central = [&](int k, double h) {
    std::vector<double> cp = c.cz, cm = c.cz;
    cp[k] += h;
    cm[k] -= h;
    return (phi(cp) - phi(cm)) / (2 * h);
  };
  phi(c.cz);
  std::vector<double> g(static_cast<std::size_t>(n + 1), 0.0);
  a.gradient(gx, gy, g);
  double worst = 0.0;
  for (int k : samples) {
    const double h = 1e-6;
    const double fd = (4.0 * central(k, 0.5 * h) - central(k, h)) / 3.0;
    const double rel = std::abs(g[k] - fd) / (std::abs(fd) + 1.0);
    worst = std::max(worst, rel);
    EXPECT_LT(rel, 1e-7) << "sample " << k << " of " << n << ": adjoint " << g[k] << ", finite difference " << fd;
  }
  return worst;
}

TEST(LqsiAdjoint, GradientMatchesFiniteDifferences) {
  const double worst = lqsiGradientError(lqsiCase(400), {0, 1, 2, 57, 200, 333, 398, 399, 400}, 3);
  std::printf("LQSI adjoint, 2 s: worst relative error %.3g\n", worst);
}

// A walk-length horizon (9.5 s) that starts at rest: the pendulum's unstable mode must not carry
// rounding error back to the first samples (the multipliers come from the value function).
TEST(LqsiAdjoint, GradientMatchesFiniteDifferencesAtTheStartOfALongHorizon) {
  LqsiCase c;
  const int n = 1900;
  for (int k = 0; k <= n; ++k) {
    const double t = k * 0.005;
    c.rx.push_back(t < 1.0 ? 0.0 : 0.1 * std::tanh(t - 1.0));
    c.ry.push_back(t < 1.0 ? 0.0 : 0.05 * std::sin(3.0 * (t - 1.0)));
    c.cz.push_back(0.68 + 0.01 * std::sin(2.0 * t));
    c.pz.push_back(0.0);
  }
  const double worst = lqsiGradientError(c, {0, 1, 2, 3, 9, 30, 100, 950, 1899, 1900}, 5);
  std::printf("LQSI adjoint, 9.5 s: worst relative error %.3g\n", worst);
}

TEST(NewtonEulerAdjoint, VectorJacobianProductsMatchFiniteDifferences) {
  const Model& model = test::adultRobot();
  std::mt19937 rng(11);
  std::normal_distribution<double> N01;
  const int nq = model.nq();
  Eigen::VectorXd q = test::randomPosture(model, 11u), qd(nq), qdd(nq), tb(nq), v(nq);
  for (int i = 0; i < nq; ++i) qd(i) = N01(rng), qdd(i) = N01(rng), tb(i) = N01(rng);
  KinematicsData kin(model);
  NewtonEulerData ne(model);
  NewtonEulerAdjointData ad(model);
  Eigen::VectorXd qb(nq), qdb(nq), qddb(nq);
  for (Side stance : {Side::Left, Side::Right}) {
    const Pose X_WS = Pose::Identity();
    auto phi = [&](const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Eigen::VectorXd& c) {
      forwardKinematicsFixedFoot(model, a, stance, X_WS, kin);
      newtonEulerFixedFoot(model, kin, b, c, stance, ne);
      return tb.dot(ne.tau);
    };
    phi(q, qd, qdd);
    newtonEulerAdjointFixedFoot(model, kin, qd, qdd, stance, ne, tb, ad, qb, qdb, qddb);
    for (int trial = 0; trial < 3; ++trial) {
      for (int i = 0; i < nq; ++i) v(i) = N01(rng);
      const double h = 1e-6;
      const double fq = (phi(q + h * v, qd, qdd) - phi(q - h * v, qd, qdd)) / (2 * h);
      const double fqd = (phi(q, qd + h * v, qdd) - phi(q, qd - h * v, qdd)) / (2 * h);
      const double fqdd = (phi(q, qd, qdd + h * v) - phi(q, qd, qdd - h * v)) / (2 * h);
      EXPECT_NEAR(qb.dot(v), fq, 1e-6 * (std::abs(fq) + 1.0)) << sideName(stance);
      EXPECT_NEAR(qdb.dot(v), fqd, 1e-6 * (std::abs(fqd) + 1.0)) << sideName(stance);
      EXPECT_NEAR(qddb.dot(v), fqdd, 1e-6 * (std::abs(fqdd) + 1.0)) << sideName(stance);
    }
  }
}

// 20 random samples over the whole walk, one in each twentieth (so the standing start is always
// among them, where the LQSI multipliers used to lose accuracy).
TEST(CzPipeline, GradientMatchesFiniteDifferencesOfTheWholeChainAt20RandomSamples) {
  const Model& model = test::adultRobot();
  CzPipelineOptions o;
  o.newton_tolerance = 1e-13;
  CzPipeline pipe(model, test::table51Plan(), o);
  const int n = pipe.samples();
  // A non-constant c_z, so every term of the chain is exercised.
  std::vector<double> cz(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) cz[k] = 0.68 + 0.01 * std::sin(2.0 * M_PI * k * pipe.dt() / 3.0);
  const CzEvaluation e = pipe.evaluate(cz);
  ASSERT_TRUE(e.ok) << e.message;
  std::vector<double> g(static_cast<std::size_t>(n));
  pipe.gradient(g);
  std::mt19937 rng(2012);
  const int stratum = n / 20;
  std::uniform_int_distribution<int> pick(0, stratum - 1);
  int worst_k = -1;
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const int k = trial * stratum + pick(rng);
    const double h = 2e-6;
    std::vector<double> cp = cz, cm = cz;
    cp[k] += h;
    cm[k] -= h;
    const CzEvaluation ep = pipe.evaluate(cp);
    const CzEvaluation em = pipe.evaluate(cm);
    ASSERT_TRUE(ep.ok && em.ok) << ep.message << em.message;
    const double fd = (ep.cost - em.cost) / (2 * h);
    const double rel = std::abs(g[k] - fd) / std::max(std::abs(fd), 1e-9);
    if (rel > worst) worst = rel, worst_k = k;
    EXPECT_LT(rel, 0.01) << "sample " << k << ": adjoint " << g[k] << ", finite difference " << fd;
  }
  std::printf("whole chain: worst relative error %.3g at sample %d (t = %.3f s)\n", worst, worst_k, worst_k * pipe.dt());
}

}  // namespace
}  // namespace walk::cog_opt
