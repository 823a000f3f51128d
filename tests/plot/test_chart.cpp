// Charts written to disk and read back with the independent decoder in png_reader.hpp.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <limits>
#include <numbers>
#include <string>

#include "png_reader.hpp"
#include "walk/plot/png_plot.hpp"

namespace wp = walk::plot;
using walk::plot::test::DecodedPng;
using walk::plot::test::readPng;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string outPath(const std::string& name) {
  const auto dir = std::filesystem::path(WALK_BINARY_DIR) / "test_plot_out";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

bool isColor(const DecodedPng& png, int x, int y, wp::Rgb c) {
  const auto p = png.at(x, y);
  return p[0] == c.r && p[1] == c.g && p[2] == c.b;
}

long countColor(const DecodedPng& png, wp::Rgb c, int y0 = 0, int y1 = -1) {
  if (y1 < 0) y1 = png.height;
  long n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = 0; x < png.width; ++x) n += isColor(png, x, y, c);
  return n;
}

bool columnHasColor(const DecodedPng& png, int x, wp::Rgb c) {
  for (int y = 0; y < png.height; ++y)
    if (isColor(png, x, y, c)) return true;
  return false;
}

wp::Series sineSeries(const std::string& label, double phase, int n = 400) {
  wp::Series s{label, {}, {}};
  for (int i = 0; i < n; ++i) {
    const double t = i * 0.01;
    s.x.push_back(t);
    s.y.push_back(std::sin(2.0 * t + phase));
  }
  return s;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "(no exception)";
}

}  // namespace

TEST(PlotChart, WritesValidPngWithEverySeriesColour) {
  wp::Chart chart{"Three sines", "t [s]", "y [m]",
                  {sineSeries("a", 0.0), sineSeries("b", 2.0), sineSeries("c", 4.0)}};
  const std::string path = outPath("three_sines.png");
  wp::writePng(path, chart, 640, 400);
  const DecodedPng png = readPng(path);  // checks signature, every chunk CRC, zlib, Adler-32
  EXPECT_EQ(png.width, 640);
  EXPECT_EQ(png.height, 400);
  EXPECT_EQ(png.chunks.front(), "IHDR");
  for (std::size_t i = 0; i < 3; ++i) {
    // A 2-px line across the plot has full-coverage pixels in nearly every column; the legend
    // swatch alone has about 60.
    EXPECT_GT(countColor(png, wp::paletteColor(i)), 400) << "series " << i;
  }
  // Title text (drawn in near-black) sits in the band above the plot area.
  EXPECT_GT(countColor(png, wp::Rgb{20, 20, 20}, 0, 40), 100);
  EXPECT_EQ(countColor(png, wp::Rgb{20, 20, 20}, 40, png.height), 0);
  const wp::Rgb white{255, 255, 255};
  EXPECT_TRUE(isColor(png, 0, 0, white));
  EXPECT_TRUE(isColor(png, png.width - 1, png.height - 1, white));
  EXPECT_GT(countColor(png, white), png.width * png.height / 2);  // mostly background
}

TEST(PlotChart, PaletteHasDistinctColours) {
  for (std::size_t i = 0; i < 10; ++i)
    for (std::size_t j = i + 1; j < 10; ++j) {
      const wp::Rgb a = wp::paletteColor(i), b = wp::paletteColor(j);
      const int d = std::abs(a.r - b.r) + std::abs(a.g - b.g) + std::abs(a.b - b.b);
      EXPECT_GT(d, 60) << i << " vs " << j;
    }
}

TEST(PlotChart, NaNBreaksTheLine) {
  wp::Series s{"gap", {}, {}};
  for (int i = 0; i <= 100; ++i) {
    s.x.push_back(i * 0.1);
    s.y.push_back((i > 40 && i < 60) ? kNaN : 0.5 + 0.001 * i);
  }
  wp::Chart chart{"", "", "", {s}};
  chart.legend = false;
  const std::string path = outPath("nan_gap.png");
  wp::writePng(path, chart, 600, 300);
  const DecodedPng png = readPng(path);
  const wp::Rgb c = wp::paletteColor(0);
  int first = -1, last = -1;
  for (int x = 0; x < png.width; ++x)
    if (columnHasColor(png, x, c)) {
      if (first < 0) first = x;
      last = x;
    }
  ASSERT_GE(first, 0);
  const double span = last - first;
  // x = 4.0 .. 6.0 of 0 .. 10 is missing: the middle has no line, the quarters do.
  EXPECT_FALSE(columnHasColor(png, first + static_cast<int>(0.50 * span), c));
  EXPECT_FALSE(columnHasColor(png, first + static_cast<int>(0.45 * span), c));
  EXPECT_FALSE(columnHasColor(png, first + static_cast<int>(0.55 * span), c));
  EXPECT_TRUE(columnHasColor(png, first + static_cast<int>(0.25 * span), c));
  EXPECT_TRUE(columnHasColor(png, first + static_cast<int>(0.75 * span), c));
}

TEST(PlotChart, LineIsClippedToFixedRange) {
  wp::Series s{"", {0.0, 10.0}, {0.0, 10.0}};
  wp::Chart chart{"", "", "", {s}};
  chart.x_range = wp::AxisRange{0.0, 5.0};  // the line leaves through the top at x = 5
  chart.y_range = wp::AxisRange{0.0, 5.0};
  const std::string path = outPath("clipped.png");
  wp::writePng(path, chart, 400, 400);
  const DecodedPng png = readPng(path);
  const wp::Rgb c = wp::paletteColor(0);
  int top_row = png.height, right_col = -1;
  for (int y = 0; y < png.height; ++y)
    for (int x = 0; x < png.width; ++x)
      if (isColor(png, x, y, c)) {
        top_row = std::min(top_row, y);
        right_col = std::max(right_col, x);
      }
  // The frame sits right outside the plot area; no series pixel may lie above/right of it.
  const wp::Rgb frame{64, 64, 64};
  ASSERT_LT(top_row, png.height);
  EXPECT_TRUE(isColor(png, right_col + 1, top_row, frame) ||
              isColor(png, right_col, top_row - 1, frame));
}

TEST(PlotChart, ConstantAndEmptySeriesAreHandled) {
  wp::Series constant{"constant", {0, 1, 2, 3}, {2.5, 2.5, 2.5, 2.5}};
  wp::Series empty{"empty", {}, {}};
  wp::Chart chart{"constant", "x", "y", {constant, empty}};
  const std::string path = outPath("constant.png");
  ASSERT_NO_THROW(wp::writePng(path, chart, 500, 300));
  EXPECT_GT(countColor(readPng(path), wp::paletteColor(0)), 200);

  wp::Chart nothing{"nothing", "x", "y", {empty, wp::Series{"all NaN", {kNaN}, {kNaN}}}};
  const std::string path2 = outPath("empty.png");
  ASSERT_NO_THROW(wp::writePng(path2, nothing, 500, 300));
  EXPECT_EQ(readPng(path2).width, 500);

  wp::Chart no_series{"", "", "", {}};
  ASSERT_NO_THROW(wp::writePng(outPath("no_series.png"), no_series, 300, 200));
}

TEST(PlotChart, PointsStyleAndExplicitColour) {
  wp::Series s{"pts", {0, 1, 2, 3, 4}, {0, 1, 0, 1, 0}};
  s.style = wp::Style::points;
  s.color = wp::Rgb{10, 200, 30};
  s.marker_radius_px = 5.0;
  wp::Chart chart{"points", "", "", {s}};
  chart.legend = false;
  const std::string path = outPath("points.png");
  wp::writePng(path, chart, 400, 300);
  const DecodedPng png = readPng(path);
  // Five discs of radius 5: each has about pi * 4.5^2 full-coverage pixels, and no line joins them.
  const long n = countColor(png, *s.color);
  EXPECT_GT(n, 5 * 50);
  EXPECT_LT(n, 5 * 100);
}

TEST(PlotChart, MultiPanelStacksCharts) {
  wp::Series a = sineSeries("a", 0.0), b = sineSeries("b", 1.0);
  b.color = wp::Rgb{200, 0, 200};
  std::vector<wp::Chart> panels = {wp::Chart{"top", "", "a", {a}},
                                   wp::Chart{"bottom", "t [s]", "b", {b}}};
  const std::string path = outPath("panels.png");
  wp::writePng(path, panels, 600, 250);
  const DecodedPng png = readPng(path);
  EXPECT_EQ(png.width, 600);
  EXPECT_EQ(png.height, 500);
  EXPECT_GT(countColor(png, wp::paletteColor(0), 0, 250), 300);
  EXPECT_EQ(countColor(png, wp::paletteColor(0), 250, 500), 0);
  EXPECT_GT(countColor(png, *b.color, 250, 500), 300);
  EXPECT_EQ(countColor(png, *b.color, 0, 250), 0);
}

TEST(PlotChart, UnwritablePathIsNamed) {
  const std::string path = "/nonexistent-dir-for-walk-plot/out.png";
  wp::Chart chart{"", "", "", {sineSeries("a", 0.0)}};
  const std::string msg = errorOf([&] { wp::writePng(path, chart); });
  EXPECT_NE(msg.find(path), std::string::npos) << msg;
  EXPECT_NE(msg.find("cannot open"), std::string::npos) << msg;
}

TEST(PlotChart, SizeMismatchNamesTheSeries) {
  wp::Series bad{"ZMP x", {0, 1, 2}, {0, 1}};
  wp::Chart chart{"gait", "", "", {sineSeries("ok", 0.0), bad}};
  const std::string path = outPath("never_written.png");
  std::filesystem::remove(path);
  const std::string msg = errorOf([&] { wp::writePng(path, chart); });
  EXPECT_NE(msg.find("'ZMP x'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("series 1"), std::string::npos) << msg;
  EXPECT_NE(msg.find("3 values"), std::string::npos) << msg;
  EXPECT_FALSE(std::filesystem::exists(path));

  const std::string panel_msg =
      errorOf([&] { wp::writePng(path, std::vector<wp::Chart>{wp::Chart{}, chart}); });
  EXPECT_NE(panel_msg.find("panel 1 'gait'"), std::string::npos) << panel_msg;
}

TEST(PlotChart, OtherBadInputIsRejectedWithTheValue) {
  wp::Chart chart{"", "", "", {sineSeries("a", 0.0)}};
  EXPECT_NE(errorOf([&] { wp::writePng(outPath("x.png"), chart, 50, 600); }).find("width_px 50"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { wp::writePng(outPath("x.png"), std::vector<wp::Chart>{}); })
                .find("no panels"),
            std::string::npos);
  chart.y_range = wp::AxisRange{1.0, 1.0};
  EXPECT_NE(errorOf([&] { wp::writePng(outPath("x.png"), chart); }).find("y_range"),
            std::string::npos);
  chart.y_range.reset();
  chart.series[0].line_width_px = 0.0;
  EXPECT_NE(errorOf([&] { wp::writePng(outPath("x.png"), chart); }).find("line_width_px"),
            std::string::npos);
}

TEST(PlotChart, ExtremeValuesDoNotBreakRendering) {
  const double inf = std::numeric_limits<double>::infinity();
  wp::Series s{"wild", {0, 1, 2, 3, 4, 5}, {0, inf, 1e300, -1e300, 1, -inf}};
  wp::Chart chart{"", "", "", {s}};
  chart.y_range = wp::AxisRange{-1.0, 2.0};
  ASSERT_NO_THROW(wp::writePng(outPath("extreme.png"), chart, 400, 300));
  EXPECT_GT(countColor(readPng(outPath("extreme.png")), wp::paletteColor(0)), 50);

  // Auto-ranging over data spanning nearly the whole double range.
  wp::Series huge{"huge", {-1.7e308, 0.0, 1.7e308}, {1.7e308, 0.0, -1.7e308}};
  ASSERT_NO_THROW(wp::writePng(outPath("huge.png"), wp::Chart{"", "", "", {huge}}, 400, 300));
  EXPECT_GT(countColor(readPng(outPath("huge.png")), wp::paletteColor(0)), 100);
}

TEST(PlotChart, SmallestSizesRender) {
  wp::Chart chart{"A title that is long for the width", "x label", "y label",
                  {sineSeries("first", 0.0), sineSeries("second", 1.0), sineSeries("third", 2.0),
                   sineSeries("fourth", 3.0), sineSeries("fifth", 4.0), sineSeries("sixth", 5.0)}};
  ASSERT_NO_THROW(wp::writePng(outPath("small.png"), chart, 200, 200));
  EXPECT_EQ(readPng(outPath("small.png")).height, 200);
  ASSERT_NO_THROW(wp::writePng(outPath("small_panels.png"), std::vector<wp::Chart>{chart, chart},
                               200, 150));
  EXPECT_EQ(readPng(outPath("small_panels.png")).height, 300);
}
