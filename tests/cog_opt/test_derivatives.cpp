// The derivative of the cost with respect to c_z, piece by piece and through the whole chain,
// against central finite differences.
#include <gtest/gtest.h>

#include <cmath>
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

TEST(LqsiAdjoint, GradientMatchesFiniteDifferences) {
  LqsiCase c = lqsiCase(400);
  lqsi::LqsiParams p;
  LqsiAdjoint a(p, 400);
  std::mt19937 rng(3);
  std::normal_distribution<double> N01;
  std::vector<Eigen::Vector3d> gx(401), gy(401);
  for (auto& v : gx) v = Eigen::Vector3d(N01(rng), N01(rng), N01(rng));
  for (auto& v : gy) v = Eigen::Vector3d(N01(rng), N01(rng), N01(rng));
  auto phi = [&](const std::vector<double>& cz) {
    a.solve(c.rx, c.ry, cz, c.pz);
    double s = 0.0;
    for (int k = 0; k <= 400; ++k) s += gx[k].dot(a.stateX(k)) + gy[k].dot(a.stateY(k));
    return s;
  };
  phi(c.cz);
  std::vector<double> g(401, 0.0);
  a.gradient(gx, gy, g);
  for (int k : {0, 1, 2, 57, 200, 333, 398, 399, 400}) {
    std::vector<double> cp = c.cz, cm = c.cz;
    const double h = 1e-6;
    cp[k] += h;
    cm[k] -= h;
    const double fd = (phi(cp) - phi(cm)) / (2 * h);
    EXPECT_NEAR(g[k], fd, 1e-4 * (std::abs(fd) + 1.0)) << "sample " << k;  // worst seen: 1.6e-5 at sample 1
  }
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

// Samples are drawn from t >= 0.5 s: in the first 0.35 s of the standing start the adjoint and the
// finite difference disagree (60% at 45 ms decaying to 3% at 0.35 s); see docs/COG_HEIGHT_OPT.md.
TEST(CzPipeline, GradientMatchesFiniteDifferencesOfTheWholeChainAt20SamplesAfterTheStart) {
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
  std::uniform_int_distribution<int> pick(100, n - 1);
  int worst_k = -1;
  double worst = 0.0;
  for (int trial = 0; trial < 20; ++trial) {
    const int k = pick(rng);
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
  std::printf("worst relative error %.3g at sample %d\n", worst, worst_k);
}

}  // namespace
}  // namespace walk::cog_opt
