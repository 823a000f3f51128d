// The LQSI recursion against a dense brute-force solve, against the dissertation's own gain
// formulas (4-26..4-34), and its preview gains (4-39..4-41, Fig. 4-8, section 4.4.3).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>

#include "lqsi_test_helpers.hpp"
#include "walk/lqsi/lqsi_controller.hpp"
#include "walk/lqsi/pendulum_preview_gains.hpp"
#include "walk/lqsi/riccati.hpp"

using namespace walk::lqsi;
using walk::lqsi::test::Samples;

namespace {

using MatL = Eigen::Matrix<long double, Eigen::Dynamic, Eigen::Dynamic>;
using VecL = Eigen::Matrix<long double, Eigen::Dynamic, 1>;

// Minimises the LQSI cost of the header by forming x = X0 + M u over the whole horizon and
// solving the normal equations in long double. Uses the controller's A_k, B_k and S_inf, so
// it checks the recursion (not the discretisation).
std::vector<Eigen::Vector3d> bruteForce(const LqsiController& c, const LqsiParams& p,
                                        const Eigen::Vector3d& x0, const std::vector<double>& r) {
  const int n = c.samples();
  const int nx = 3 * (n + 1);
  MatL M = MatL::Zero(nx, n);
  VecL X0 = VecL::Zero(nx);
  X0.head(3) = x0.cast<long double>();
  for (int k = 0; k < n; ++k) {
    const Eigen::Matrix<long double, 3, 3> A = c.stage(k).A.cast<long double>();
    const Eigen::Matrix<long double, 3, 1> B = c.stage(k).B.cast<long double>();
    X0.segment(3 * (k + 1), 3) = A * X0.segment(3 * k, 3);
    M.block(3 * (k + 1), 0, 3, n) = A * M.block(3 * k, 0, 3, n);
    M.block(3 * (k + 1), k, 3, 1) += B;
  }
  const Eigen::Matrix<long double, 3, 3> Qx = p.Qx.cast<long double>();
  MatL H = MatL::Zero(n, n);
  VecL g = VecL::Zero(n);
  for (int k = 0; k < n; ++k) {
    const MatL dM = M.block(3 * (k + 1), 0, 3, n) - M.block(3 * k, 0, 3, n);
    const VecL dX = X0.segment(3 * (k + 1), 3) - X0.segment(3 * k, 3);
    H += dM.transpose() * Qx * dM;
    g += dM.transpose() * Qx * dX;
    const MatL pM = M.block(3 * k + 2, 0, 1, n);
    H += static_cast<long double>(p.Q) * pM.transpose() * pM;
    g += static_cast<long double>(p.Q) * pM.transpose() * (X0(3 * k + 2) - r[k]);
    H(k, k) += p.R;
  }
  const Eigen::Matrix<long double, 3, 3> S = c.terminalRiccati().cast<long double>();
  const MatL MN = M.block(3 * n, 0, 3, n);
  H += MN.transpose() * S * MN;
  Eigen::Matrix<long double, 3, 1> q(0, 0, static_cast<long double>(p.Q) * r[n]);
  g += MN.transpose() * (S * X0.segment(3 * n, 3) - q);
  const VecL u = H.ldlt().solve(-g);
  const VecL x = X0 + M * u;
  std::vector<Eigen::Vector3d> out(n + 1);
  for (int k = 0; k <= n; ++k) out[k] = x.segment(3 * k, 3).cast<double>();
  return out;
}

double maxRelativeDifference(const std::vector<Eigen::Vector3d>& a,
                             const std::function<Eigen::Vector3d(int)>& b) {
  double scale = 0.0, diff = 0.0;
  for (int k = 0; k < static_cast<int>(a.size()); ++k) {
    scale = std::max(scale, a[k].cwiseAbs().maxCoeff());
    diff = std::max(diff, (a[k] - b(k)).cwiseAbs().maxCoeff());
  }
  return diff / scale;
}

}  // namespace

TEST(LqsiRecursion, EqualsBruteForceLeastSquaresWithRandomHeights) {
  for (unsigned seed : {1u, 2u, 3u}) {
    for (Hold hold : {Hold::zero_order, Hold::triangular}) {
      const Samples s = walk::lqsi::test::randomSamples(31, seed);
      LqsiParams p;
      p.dt_s = 0.02;
      p.hold = hold;
      LqsiController c(p, 30);
      const Eigen::Vector3d x0(s.rx[0], 0.0, s.rx[0]), y0(s.ry[0], 0.0, s.ry[0]);
      c.plan(x0, y0, s.window());
      // the random heights give w^2 of both signs
      double w2_min = 1e9, w2_max = -1e9;
      for (int k = 0; k <= 30; ++k) {
        w2_min = std::min(w2_min, c.omegaSquared(k));
        w2_max = std::max(w2_max, c.omegaSquared(k));
      }
      EXPECT_LT(w2_min, 0.0);
      EXPECT_GT(w2_max, 0.0);
      const auto bx = bruteForce(c, p, x0, s.rx);
      const auto by = bruteForce(c, p, y0, s.ry);
      EXPECT_LT(maxRelativeDifference(bx, [&](int k) { return c.stateX(k); }), 1e-8);
      EXPECT_LT(maxRelativeDifference(by, [&](int k) { return c.stateY(k); }), 1e-8);
    }
  }
}

TEST(LqsiRecursion, EqualsBruteForceAtDefaultSampleTime) {
  const Samples s = walk::lqsi::test::walkingSamples(60, 0.005, 12.0);
  LqsiParams p;
  LqsiController c(p, 59);
  const Eigen::Vector3d x0(s.rx[0], 0.0, s.rx[0]), y0(s.ry[0], 0.0, s.ry[0]);
  // start off the reference so the solution is not trivial
  c.plan(x0 + Eigen::Vector3d(0.01, 0.05, 0.0), y0, s.window());
  const auto bx = bruteForce(c, p, x0 + Eigen::Vector3d(0.01, 0.05, 0.0), s.rx);
  EXPECT_LT(maxRelativeDifference(bx, [&](int k) { return c.stateX(k); }), 1e-8);
}

TEST(LqsiRecursion, DissertationGainFormulasGiveTheSameGains) {
  // (4-26..4-34) evaluated in long double from the controller's S_{k+1}, A_k, B_k: the
  // dissertation's forms (with D^-1, I - S D^-1 B M^-1 B^T) lose digits in double.
  using M3 = Eigen::Matrix<long double, 3, 3>;
  using V3 = Eigen::Matrix<long double, 3, 1>;
  using R3 = Eigen::Matrix<long double, 1, 3>;
  const Samples s = walk::lqsi::test::walkingSamples(400, 0.005, 16.33);
  LqsiParams p;
  LqsiController c(p, 399);
  c.plan(Eigen::Vector3d(0.0, 0.0, 0.0), Eigen::Vector3d(0.0, 0.0, 0.0), s.window());
  const int n = c.samples();
  const M3 Qx = p.Qx.cast<long double>();
  const M3 I = M3::Identity();
  const long double Q = p.Q, R = p.R;
  M3 CQC = M3::Zero();
  CQC(2, 2) = Q;
  V3 v(0.0L, 0.0L, Q * s.ry[n]);  // (B-6)
  std::vector<R3> Kv_diss(n);
  std::vector<V3> v_next(n);
  long double worst_K = 0, worst_Kv = 0, worst_S = 0;
  for (int k = n - 1; k >= 0; --k) {
    const M3 A = c.stage(k).A.cast<long double>();
    const V3 B = c.stage(k).B.cast<long double>();
    const M3 S = c.riccati(k + 1).cast<long double>();
    const long double M = B.dot(Qx * B) + R;                       // (4-28)
    const M3 AI = A - I;                                           // (4-29)
    const M3 D = I + B * (1.0L / M) * B.transpose() * S;           // (4-30)
    const M3 W = A - B * (1.0L / M) * B.transpose() * Qx * AI;     // (4-31)
    const M3 Dinv = D.inverse();
    const R3 Kx = (1.0L / M) * B.transpose() * (Qx * AI + S * Dinv * W);                // (4-26)
    const R3 Kv = (1.0L / M) * B.transpose() * (I - S * Dinv * B * (1.0L / M) * B.transpose());  // (4-27)
    const M3 N = W - I;                                                                 // (4-35)
    const M3 PtP = N.transpose() * Qx * N +
                   AI.transpose() * Qx * B * (R / (M * M)) * B.transpose() * Qx * AI + CQC;  // (4-34)
    const M3 Sk = PtP + A.transpose() * S * Dinv * W;  // (4-32)
    worst_K = std::max(worst_K, (Kx - c.feedbackGain(k).cast<long double>()).norm() / Kx.norm());
    worst_Kv = std::max(worst_Kv, (Kv - c.feedforwardGain(k).cast<long double>()).norm() / Kv.norm());
    worst_S = std::max(worst_S, (Sk - c.riccati(k).cast<long double>()).norm() / Sk.norm());
    Kv_diss[k] = Kv;
    v_next[k] = v;
    v = A.transpose() * (I - S * Dinv * B * (1.0L / M) * B.transpose()) * v;  // (4-33)
    v(2) += Q * s.ry[k];
  }
  EXPECT_LT(static_cast<double>(worst_K), 1e-9);
  EXPECT_LT(static_cast<double>(worst_Kv), 1e-9);
  EXPECT_LT(static_cast<double>(worst_S), 1e-9);
  // u_k = -K_k x_k + Kv_k v_{k+1} (4-25) with the dissertation's v reproduces the plan
  long double worst_u = 0, u_scale = 0;
  for (int k = 0; k < n; ++k) {
    const long double u =
        -c.feedbackGain(k).cast<long double>().dot(c.stateY(k).cast<long double>()) +
        Kv_diss[k].dot(v_next[k]);
    worst_u = std::max(worst_u, std::abs(u - c.inputY(k)));
    u_scale = std::max(u_scale, std::abs(static_cast<long double>(c.inputY(k))));
  }
  EXPECT_LT(static_cast<double>(worst_u / u_scale), 1e-8);
}

TEST(LqsiRecursion, TerminalWeightSolvesTheStationaryRiccatiEquation) {
  const LqsiParams p;
  const double w2 = 9.81 / 0.2;
  const Eigen::Matrix3d S = LqsiController::stationaryRiccati(p, w2);
  PendulumStage st;
  discretiseZoh(w2, p.dt_s, st);
  // one step of the LQSI recursion maps S_inf to itself (4-38)
  const Eigen::Matrix3d AI = st.A - Eigen::Matrix3d::Identity();
  const Eigen::Vector3d& B = st.B;
  const double G = p.R + B.dot(p.Qx * B) + B.dot(S * B);
  const Eigen::Vector3d H = AI.transpose() * p.Qx * B + st.A.transpose() * S * B;
  Eigen::Matrix3d S1 = AI.transpose() * p.Qx * AI + st.A.transpose() * S * st.A - H * H.transpose() / G;
  S1(2, 2) += p.Q;
  EXPECT_LT((S1 - S).norm(), 1e-10 * S.norm());
  // and a long constant-height horizon settles to it (S_k is stationary)
  const std::size_t len = 401;
  Samples s;
  s.rx.assign(len, 0.0);
  s.ry.assign(len, 0.0);
  s.cz.assign(len, 0.2);
  s.pz.assign(len, 0.0);
  LqsiController c(p, 400);
  c.plan(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), s.window());
  EXPECT_LT((c.riccati(0) - S).norm(), 1e-10 * S.norm());
}

TEST(LqsiPreviewGains, MatchThePreviewControllerAtConstantHeightWhenQxIsSmall) {
  const double z = 0.2, T = 0.005;
  const int count = 320;  // 1.6 s
  const PendulumPreviewGains ref = pendulumPreviewGains(9.81 / z, T, 1e6, 1e-3, count);
  Samples s;
  const std::size_t len = 381;  // 1.9 s
  s.rx.assign(len, 0.0);
  s.ry.assign(len, 0.0);
  s.cz.assign(len, z);
  s.pz.assign(len, 0.0);
  std::vector<double> f(count);
  auto maxDeviation = [&](const Eigen::Matrix3d& Qx) {
    LqsiParams p;
    p.Qx = Qx;
    LqsiController c(p, static_cast<int>(len) - 1);
    c.plan(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), s.window());
    c.previewGains(0, f);
    double dev = 0.0;
    for (int j = 0; j < count; ++j) dev = std::max(dev, std::abs(f[j] - ref.f[j]));
    return dev / std::abs(ref.f[0]);
  };
  // Qx -> 0 is the preview problem (4-16) itself: identical gains
  EXPECT_LT(maxDeviation(1e-9 * Eigen::Matrix3d::Identity()), 1e-6);
  // the dissertation's Qx = diag(10, 0, 1) << Q = 1e6: "almost the same" (section 4.4.3)
  const double dev_default = maxDeviation(Eigen::Vector3d(10.0, 0.0, 1.0).asDiagonal());
  RecordProperty("max_gain_deviation_default_qx", std::to_string(dev_default));
  EXPECT_LT(dev_default, 0.1);  // measured 6.8 % of f_1
}

TEST(LqsiPreviewGains, DecayBelowOnePercentWithin1p6SecondsFig4_8) {
  const double T = 0.005;
  for (double max_acc : {0.0, 3.0, 8.0}) {  // w = 0, 10, 16.33 rad/s
    const double w = std::sqrt(max_acc / 0.03);
    const Samples s = walk::lqsi::test::walkingSamples(501, T, w);
    LqsiController c(LqsiParams{}, 500);
    c.plan(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), s.window());
    std::vector<double> f(480);
    c.previewGains(0, f);
    double tail = 0.0;
    for (int j = 319; j < 480; ++j) tail = std::max(tail, std::abs(f[j]));  // j+1 >= 1.6 s / T
    SCOPED_TRACE("max c_z acceleration " + std::to_string(max_acc));
    EXPECT_GT(f[0], 0.0);
    EXPECT_LT(tail, 0.01 * std::abs(f[0]));
  }
}
