// Baselines: conventional optimal tracking diverges, the modified one does not (Fig. 4-13/4-14);
// the cart-table preview servo tracks at constant height.
#include <gtest/gtest.h>

#include <cmath>

#include "lqsi_test_helpers.hpp"
#include "walk/lqsi/optimal_tracking.hpp"
#include "walk/lqsi/pattern_generator.hpp"
#include "walk/lqsi/preview_control.hpp"
#include "walk/lqsi/true_zmp.hpp"

using namespace walk::lqsi;

namespace {

// Fig. 4-10-like input: the COG height varies for 3 s and then stays; lateral walking ZMP.
walk::lqsi::test::Samples fig410(std::size_t len, double T) {
  auto s = walk::lqsi::test::walkingSamples(len, T, 0.0);
  for (std::size_t k = 0; k < len; ++k) {
    const double t = static_cast<double>(k) * T;
    s.cz[k] = 0.2 + (t < 3.0 ? 0.02 * std::sin(2.0 * M_PI * t / 1.5) : 0.0);
  }
  return s;
}

double maxCogDeviation(const TrackingSolution& sol, const walk::lqsi::test::Samples& s) {
  double m = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) m = std::max(m, std::abs(sol.y[k](0) - s.ry[k]));
  return m;
}

}  // namespace

TEST(OptimalTracking, ConventionalDivergesModifiedStaysBounded) {
  const double T = 0.005;
  const auto s = fig410(1201, T);  // 6 s
  const Eigen::Vector3d x0(s.rx[0], 0, s.rx[0]), y0(s.ry[0], 0, s.ry[0]);
  const TrackingSolution conv = solveOptimalTracking(OptimalTrackingParams::conventional(), x0,
                                                     y0, s.rx, s.ry, s.cz, s.pz);
  const TrackingSolution mod = solveOptimalTracking(OptimalTrackingParams::modified(), x0, y0,
                                                    s.rx, s.ry, s.cz, s.pz);
  const double conv_dev = maxCogDeviation(conv, s);
  const double mod_dev = maxCogDeviation(mod, s);
  RecordProperty("conventional_max_cog_deviation_m", std::to_string(conv_dev));
  RecordProperty("modified_max_cog_deviation_m", std::to_string(mod_dev));
  EXPECT_GT(conv_dev, 10.0);   // Fig. 4-13: the COG runs away
  EXPECT_LT(mod_dev, 0.1);     // Fig. 4-14: bounded, COG near the ZMP
  // both track the ZMP state itself
  double zmp_err = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) zmp_err = std::max(zmp_err, std::abs(mod.y[k](2) - s.ry[k]));
  EXPECT_LT(zmp_err, 5e-3);
  // the modified plan's true ZMP follows the reference
  std::vector<double> cy;
  for (const auto& y : mod.y) cy.push_back(y(0));
  const std::vector<double> p = trueZmp(cy, s.cz, s.pz, T);
  double mean = 0.0;
  for (std::size_t k = 0; k < s.size(); ++k) mean += std::abs(p[k] - s.ry[k]);
  EXPECT_LT(mean / s.size(), 5e-3);
}

TEST(PreviewControl, TracksTheReferenceAtConstantHeight) {
  const double T = 0.005, z = 0.2;
  PreviewParams pp;
  pp.cog_height_m = z;
  const PreviewController pc(pp);
  EXPECT_EQ(pc.previewSamples(), 320);
  const std::size_t len = 1600;
  auto s = walk::lqsi::test::walkingSamples(len + 321, T, 0.0, 0.0, z);
  PreviewAxisState st;
  st.x << s.ry[0], 0, 0;
  std::vector<double> c;
  double max_model_err = 0.0;
  for (std::size_t k = 0; k < len; ++k) {
    c.push_back(st.x(0));
    max_model_err = std::max(max_model_err, std::abs(pc.zmp(st.x) - s.ry[k]));
    pc.step(st, std::span<const double>(s.ry).subspan(k, 321));
  }
  EXPECT_LT(max_model_err, 5e-3);
  // at constant height the cart-table ZMP is the true pendulum ZMP
  const std::vector<double> cz(len, z), pz(len, 0.0);
  const std::vector<double> p = trueZmp(c, cz, pz, T);
  double mean = 0.0;
  for (std::size_t k = 0; k < len; ++k) mean += std::abs(p[k] - s.ry[k]);
  EXPECT_LT(mean / len, 1e-3);
  // preview gains decay (Kajita 2003, Fig. 5): the 1.6 s gain is tiny against the first
  double gmax = 0.0;
  for (double g : pc.previewGains()) gmax = std::max(gmax, std::abs(g));
  EXPECT_LT(std::abs(pc.previewGains().back()), 0.01 * gmax);
}

// One enum names the pattern generators everywhere (offline planner, controller, scenarios).
TEST(PatternGenerator, NamesRoundTripAndUnknownIsNamed) {
  using walk::lqsi::PatternGenerator;
  for (PatternGenerator p : {PatternGenerator::lqsi, PatternGenerator::preview, PatternGenerator::tracking,
                             PatternGenerator::modified})
    EXPECT_EQ(walk::lqsi::parsePatternGenerator(walk::lqsi::patternGeneratorName(p)), p);
  EXPECT_STREQ(walk::lqsi::patternGeneratorName(PatternGenerator::preview), "preview");
  try {
    walk::lqsi::parsePatternGenerator("cart");
    ADD_FAILURE() << "'cart' was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'cart'"), std::string::npos) << e.what();
  }
}
