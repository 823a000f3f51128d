// Nice tick steps and tick labels.
#include <gtest/gtest.h>

#include <limits>

#include "walk/plot/ticks.hpp"

namespace wp = walk::plot;

TEST(PlotTicks, NiceStepRoundsUpTo125) {
  EXPECT_DOUBLE_EQ(wp::niceStep(0.13), 0.2);
  EXPECT_DOUBLE_EQ(wp::niceStep(1.0), 1.0);
  EXPECT_DOUBLE_EQ(wp::niceStep(3.0), 5.0);
  EXPECT_DOUBLE_EQ(wp::niceStep(7.0), 10.0);
  EXPECT_DOUBLE_EQ(wp::niceStep(0.0004), 0.0005);
  EXPECT_DOUBLE_EQ(wp::niceStep(1500.0), 2000.0);
}

TEST(PlotTicks, StepIsTheNearestNiceValue) {
  EXPECT_DOUBLE_EQ(wp::niceTicks(0.0, 10.0, 4).step, 2.0);   // raw 2.5 -> 2
  EXPECT_DOUBLE_EQ(wp::niceTicks(0.0, 10.0, 3).step, 5.0);   // raw 3.3 -> 5
  EXPECT_DOUBLE_EQ(wp::niceTicks(0.0, 4.16, 4).step, 1.0);   // raw 1.04 -> 1
}

TEST(PlotTicks, AtLeastThreeTicks) {
  // Raw step 1.1 -> 1 gives only -1, 0, 1 inside [-1.08, 1.08]; with 2 intervals asked for, the
  // step must not grow to 2 (one tick).
  const auto t = wp::niceTicks(-1.08, 1.08, 2);
  EXPECT_GE(t.values.size(), 3u);
  const auto narrow = wp::niceTicks(0.95, 1.05, 1);  // raw 0.1, but 0.9..1.1 has one tick inside
  EXPECT_GE(narrow.values.size(), 3u);
}

TEST(PlotTicks, TicksAreMultiplesInsideTheInterval) {
  const auto t = wp::niceTicks(-0.13, 1.07, 6);
  EXPECT_DOUBLE_EQ(t.step, 0.2);
  ASSERT_EQ(t.values.size(), 6u);
  EXPECT_DOUBLE_EQ(t.values.front(), 0.0);
  EXPECT_NEAR(t.values.back(), 1.0, 1e-12);
  EXPECT_EQ(wp::formatTicks(t.values, t.step),
            (std::vector<std::string>{"0.0", "0.2", "0.4", "0.6", "0.8", "1.0"}));
}

TEST(PlotTicks, NegativeZeroPrintsAsZero) {
  const auto t = wp::niceTicks(-1.0, 1.0, 4);
  const auto labels = wp::formatTicks(t.values, t.step);
  EXPECT_EQ(labels, (std::vector<std::string>{"-1.0", "-0.5", "0.0", "0.5", "1.0"}));
}

TEST(PlotTicks, CoarserStepFollowsTheSequence) {
  EXPECT_DOUBLE_EQ(wp::coarserTicks(0, 10, 1.0).step, 2.0);
  EXPECT_DOUBLE_EQ(wp::coarserTicks(0, 10, 2.0).step, 5.0);
  EXPECT_DOUBLE_EQ(wp::coarserTicks(0, 100, 5.0).step, 10.0);
}

TEST(PlotTicks, ScientificForLargeAndTinyValues) {
  EXPECT_EQ(wp::formatTicks({0.0, 5e5, 1e6, 1.5e6}, 5e5),
            (std::vector<std::string>{"0", "0.5e6", "1.0e6", "1.5e6"}));
  EXPECT_EQ(wp::formatTicks({2e-5, 4e-5}, 2e-5), (std::vector<std::string>{"2e-5", "4e-5"}));
  EXPECT_EQ(wp::formatTicks({-3e7}, 1e7), (std::vector<std::string>{"-3e7"}));
}

TEST(PlotTicks, DegenerateIntervalsGiveNoTicks) {
  EXPECT_TRUE(wp::niceTicks(1.0, 1.0, 5).values.empty());
  EXPECT_TRUE(wp::niceTicks(0.0, std::numeric_limits<double>::infinity(), 5).values.empty());
  EXPECT_TRUE(wp::niceTicks(-1.7e308, 1.7e308, 5).values.empty());  // span overflows
}
