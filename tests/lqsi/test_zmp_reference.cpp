// ZMP reference segments joined by 9th-degree polynomials (section 7.3).
#include <gtest/gtest.h>

#include "walk/lqsi/straight_walk_reference.hpp"
#include "walk/lqsi/zmp_reference.hpp"

using namespace walk::lqsi;

TEST(ZmpReference, NinthDegreeBlendHasFourVanishingDerivativesAtBothEnds) {
  EXPECT_DOUBLE_EQ(smoothStep9(0.0), 0.0);
  EXPECT_DOUBLE_EQ(smoothStep9(1.0), 1.0);
  EXPECT_NEAR(smoothStep9(0.5), 0.5, 1e-15);
  // derivatives 1..4 by finite differences near the ends are ~ h^(5-d)
  const double h = 1e-3;
  for (double t0 : {0.0, 1.0}) {
    const double sgn = t0 == 0.0 ? 1.0 : -1.0;
    const double d = std::abs(smoothStep9(t0 + sgn * h) - smoothStep9(t0));
    EXPECT_LT(d, 200.0 * std::pow(h, 5));
  }
  // analytic derivative against a central difference
  for (double t : {0.1, 0.37, 0.8}) {
    const double e = 1e-6;
    EXPECT_NEAR(smoothStep9Derivative(t), (smoothStep9(t + e) - smoothStep9(t - e)) / (2 * e), 1e-7);
    EXPECT_NEAR(smoothStep9SecondDerivative(t),
                (smoothStep9Derivative(t + e) - smoothStep9Derivative(t - e)) / (2 * e), 1e-5);
  }
}

TEST(ZmpReference, SegmentsIn3D) {
  ZmpReference r(Eigen::Vector3d(0.0, 0.0, 0.0));
  r.hold(1.0).moveTo(Eigen::Vector3d(0.1, -0.04, 0.02), 0.2).hold(0.6);
  EXPECT_DOUBLE_EQ(r.duration(), 1.8);
  EXPECT_TRUE(r.position(0.5).isZero());
  EXPECT_TRUE(r.position(1.5).isApprox(Eigen::Vector3d(0.1, -0.04, 0.02)));
  EXPECT_TRUE(r.position(1.1).isApprox(Eigen::Vector3d(0.05, -0.02, 0.01)));
  EXPECT_TRUE(r.velocity(0.5).isZero());
  EXPECT_GT(r.velocity(1.1).x(), 0.0);
  EXPECT_TRUE(r.position(99.0).isApprox(r.endPoint()));
  EXPECT_THROW(r.moveTo(Eigen::Vector3d::Zero(), 0.0), std::invalid_argument);
  EXPECT_THROW(r.hold(-1.0), std::invalid_argument);
}

TEST(ZmpReference, StraightWalkAlternatesFeet) {
  StraightWalk w;
  const ZmpReference r = straightWalkZmp(w);
  EXPECT_NEAR(r.duration(), w.initial_s + w.steps * (w.dsp_s + w.ssp_s) + w.dsp_s + w.final_s,
              1e-12);
  const double first_ssp = w.initial_s + w.dsp_s + 0.5 * w.ssp_s;
  EXPECT_NEAR(r.position(first_ssp).y(), -0.5 * w.step_width_m, 1e-12);  // right foot first
  EXPECT_NEAR(r.position(first_ssp + w.dsp_s + w.ssp_s).y(), 0.5 * w.step_width_m, 1e-12);
  EXPECT_NEAR(r.position(first_ssp + w.dsp_s + w.ssp_s).x(), w.step_length_m, 1e-12);
  EXPECT_NEAR(r.endPoint().y(), 0.0, 1e-12);
}
