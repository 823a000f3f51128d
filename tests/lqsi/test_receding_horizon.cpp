// Receding-horizon use of the LQSI controller: re-plan over a window and advance one step.
#include <gtest/gtest.h>

#include "allocation_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

#include "lqsi_test_helpers.hpp"
#include "walk/lqsi/lqsi_controller.hpp"
#include "walk/lqsi/true_zmp.hpp"


using namespace walk::lqsi;
using walk::lqsi::test::Samples;

namespace {

ReferenceWindow windowAt(const Samples& s, std::size_t start, std::size_t len) {
  ReferenceWindow w{std::span<const double>(s.rx).subspan(start, len),
                    std::span<const double>(s.ry).subspan(start, len),
                    std::span<const double>(s.cz).subspan(start, len),
                    std::span<const double>(s.pz).subspan(start, len)};
  if (start > 0) w.cog_z_before_m = s.cz[start - 1];
  return w;
}

}  // namespace

TEST(LqsiRecedingHorizon, ReplanDoesNotAllocate) {
  const Samples s = walk::lqsi::test::walkingSamples(800, 0.005, 14.0);
  LqsiController c(LqsiParams{}, 380);
  Eigen::Vector3d x(s.rx[0], 0.0, s.rx[0]), y(s.ry[0], 0.0, s.ry[0]);
  auto st = c.replanAndAdvance(x, y, windowAt(s, 0, 381));  // warm-up
  const long before = walk::test::allocationCount();
  for (std::size_t k = 1; k < 200; ++k) {
    st = c.replanAndAdvance(st.x, st.y, windowAt(s, k, 381));
  }
  EXPECT_EQ(walk::test::allocationCount() - before, 0);
  // sanity: the counter does count
  const long probe = walk::test::allocationCount();
  auto* v = new std::vector<double>(10);
  EXPECT_GT(walk::test::allocationCount(), probe);
  delete v;
}

TEST(LqsiRecedingHorizon, ShrinkingWindowReproducesTheFullHorizonPlan) {
  // Principle of optimality: re-planning from the planned state over the remaining samples
  // gives the same trajectory.
  const Samples s = walk::lqsi::test::walkingSamples(301, 0.005, 16.0);
  const int n = 300;
  LqsiController full(LqsiParams{}, n);
  const Eigen::Vector3d x0(s.rx[0], 0.0, s.rx[0]), y0(s.ry[0], 0.0, s.ry[0]);
  full.plan(x0, y0, s.window());
  LqsiController rh(LqsiParams{}, n);
  Eigen::Vector3d x = x0, y = y0;
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    const auto st = rh.replanAndAdvance(x, y, windowAt(s, k, n + 1 - k));
    x = st.x;
    y = st.y;
    worst = std::max({worst, (x - full.stateX(k + 1)).norm(), (y - full.stateY(k + 1)).norm()});
  }
  EXPECT_LT(worst, 1e-10);
}

TEST(LqsiRecedingHorizon, FixedWindowOf1p9SecondsTracksLikeTheOfflinePlan) {
  const double T = 0.005;
  const std::size_t len = 2400, win = 381;
  Samples s = walk::lqsi::test::walkingSamples(len + win, T, 14.0);
  LqsiController full(LqsiParams{}, static_cast<int>(len + win - 1));
  const Eigen::Vector3d x0(s.rx[0], 0.0, s.rx[0]), y0(s.ry[0], 0.0, s.ry[0]);
  full.plan(x0, y0, s.window());
  LqsiController rh(LqsiParams{}, static_cast<int>(win - 1));
  Eigen::Vector3d x = x0, y = y0;
  std::vector<double> cx{x(0)}, cy{y(0)};
  double worst = 0.0;
  for (std::size_t k = 0; k + 1 < len; ++k) {
    const auto st = rh.replanAndAdvance(x, y, windowAt(s, k, win));
    x = st.x;
    y = st.y;
    cx.push_back(x(0));
    cy.push_back(y(0));
    worst = std::max({worst, std::abs(x(0) - full.stateX(static_cast<int>(k + 1))(0)),
                      std::abs(y(0) - full.stateY(static_cast<int>(k + 1))(0))});
  }
  // a 1.9 s window (section 4.4.3) leaves the COG within 0.1 mm of the whole-horizon plan
  EXPECT_LT(worst, 1e-4);
  const std::vector<double> cz(s.cz.begin(), s.cz.begin() + len), pz(s.pz.begin(), s.pz.begin() + len);
  const std::vector<double> px = trueZmp(cx, cz, pz, T), py = trueZmp(cy, cz, pz, T);
  double err = 0.0;
  for (std::size_t k = 0; k < len; ++k) err += std::hypot(px[k] - s.rx[k], py[k] - s.ry[k]);
  EXPECT_LT(err / len, 2e-3);
}
