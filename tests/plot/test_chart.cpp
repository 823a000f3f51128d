// Charts written to disk and read back with cairo's PNG loader (cairo_png.hpp).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <numbers>
#include <string>

#include "cairo_png.hpp"
#include "walk/plot/png_plot.hpp"

namespace wp = walk::plot;
using DecodedPng = walk::plot::test::PngImage;
using walk::plot::test::readPng;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::string outPath(const std::string& name) {
  const auto dir = std::filesystem::path(WALK_BINARY_DIR) / "test_plot_out";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

bool isColor(const DecodedPng& png, int x, int y, wp::Rgb c) { return png.at(x, y) == c; }

// The first 24 bytes of a PNG file: the signature, then the IHDR chunk's length, type, width and
// height (big-endian).
struct PngHeader {
  bool signature_ok = false;
  std::string first_chunk;
  std::uint32_t width = 0, height = 0;
};

PngHeader readHeader(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::array<unsigned char, 24> b{};
  f.read(reinterpret_cast<char*>(b.data()), b.size());
  PngHeader h;
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1A, '\n'};
  h.signature_ok = f.gcount() == 24 && std::equal(sig, sig + 8, b.begin());
  h.first_chunk.assign(b.begin() + 12, b.begin() + 16);
  auto be32 = [&](int i) {
    return (std::uint32_t{b[i]} << 24) | (std::uint32_t{b[i + 1]} << 16) |
           (std::uint32_t{b[i + 2]} << 8) | b[i + 3];
  };
  h.width = be32(16);
  h.height = be32(20);
  return h;
}

// The plot area's frame: the bounding box of frame-coloured pixels in rows/columns that hold a
// long run of them (tick marks are short).
struct Frame {
  int left = -1, right = -1, top = -1, bottom = -1;  // the frame pixels themselves
};

Frame findFrame(const DecodedPng& png, wp::Rgb frame_color, int y0 = 0, int y1 = -1) {
  if (y1 < 0) y1 = png.height;
  Frame f;
  for (int y = y0; y < y1; ++y) {
    int run = 0;
    for (int x = 0; x < png.width; ++x) run += isColor(png, x, y, frame_color);
    if (run > png.width / 3) {
      if (f.top < 0) f.top = y;
      f.bottom = y;
    }
  }
  for (int x = 0; x < png.width; ++x) {
    int run = 0;
    for (int y = y0; y < y1; ++y) run += isColor(png, x, y, frame_color);
    if (run > (y1 - y0) / 3) {
      if (f.left < 0) f.left = x;
      f.right = x;
    }
  }
  return f;
}

// Pixels in a rectangle darker than the grid lines (text, lines, frame).
long darkPixels(const DecodedPng& png, int x0, int y0, int x1, int y1) {
  long n = 0;
  for (int y = std::max(0, y0); y < std::min(png.height, y1); ++y)
    for (int x = std::max(0, x0); x < std::min(png.width, x1); ++x) {
      const wp::Rgb p = png.at(x, y);
      n += p.r + p.g + p.b < 3 * 160;
    }
  return n;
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
  const PngHeader header = readHeader(path);
  EXPECT_TRUE(header.signature_ok);
  EXPECT_EQ(header.first_chunk, "IHDR");
  EXPECT_EQ(header.width, 640u);
  EXPECT_EQ(header.height, 400u);
  const DecodedPng png = readPng(path);  // libpng (through cairo) checks chunk CRCs and zlib
  EXPECT_EQ(png.width, 640);
  EXPECT_EQ(png.height, 400);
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

TEST(PlotChart, LinesLandWhereTheDataSays) {
  // A horizontal line at y = 0.25 and a vertical one at x = 0.75 on fixed [0, 1] axes.
  wp::Series h{"", {0.0, 1.0}, {0.25, 0.25}}, v{"", {0.75, 0.75}, {0.0, 1.0}};
  h.color = wp::Rgb{200, 0, 0};
  v.color = wp::Rgb{0, 0, 200};
  wp::Chart chart{"", "", "", {h, v}};
  chart.x_range = wp::AxisRange{0.0, 1.0};
  chart.y_range = wp::AxisRange{0.0, 1.0};
  const std::string path = outPath("cross.png");
  wp::writePng(path, chart, 500, 400);
  const DecodedPng png = readPng(path);
  const Frame f = findFrame(png, wp::Rgb{64, 64, 64});
  ASSERT_GE(f.left, 0);
  ASSERT_GT(f.right - f.left, 300);
  ASSERT_GT(f.bottom - f.top, 250);
  // The plot area lies between the frame pixels: data y = 0.25 is a quarter up from its bottom.
  const double y_px = f.bottom - 0.25 * (f.bottom - f.top - 1);
  const double x_px = f.left + 1 + 0.75 * (f.right - f.left - 1);
  int rows = 0, cols = 0;
  for (int y = f.top + 1; y < f.bottom; ++y)
    if (isColor(png, (f.left + f.right) / 3, y, *h.color)) {
      ++rows;
      EXPECT_NEAR(y, y_px, 1.5) << "row " << y;
    }
  for (int x = f.left + 1; x < f.right; ++x)
    if (isColor(png, x, (f.top + f.bottom) / 2, *v.color)) {
      ++cols;
      EXPECT_NEAR(x, x_px, 1.5) << "column " << x;
    }
  EXPECT_GE(rows, 1);  // a 2-px line: one or two fully covered pixels across
  EXPECT_LE(rows, 2);
  EXPECT_GE(cols, 1);
  EXPECT_LE(cols, 2);
  // Nothing of either colour outside the frame.
  for (int y = 0; y < png.height; ++y)
    for (int x = 0; x < png.width; ++x)
      if (x <= f.left || x >= f.right || y <= f.top || y >= f.bottom) {
        ASSERT_FALSE(isColor(png, x, y, *h.color)) << x << ", " << y;
        ASSERT_FALSE(isColor(png, x, y, *v.color)) << x << ", " << y;
      }
}

TEST(PlotChart, TextIsDrawnInItsPlace) {
  wp::Series s{"", {0.0, 1.0}, {0.0, 1.0}};
  const std::string path = outPath("labels.png");
  const std::string bare_path = outPath("labels_bare.png");
  wp::Chart chart{"Title", "x label", "y label", {s}};
  wp::writePng(path, chart, 600, 400);
  wp::writePng(bare_path, wp::Chart{"", "", "", {s}}, 600, 400);
  const DecodedPng png = readPng(path), bare = readPng(bare_path);
  const Frame f = findFrame(png, wp::Rgb{64, 64, 64});
  ASSERT_GE(f.left, 0);
  const int mid_x = (f.left + f.right) / 2, mid_y = (f.top + f.bottom) / 2;
  // Title: above the frame, centred on the plot.
  EXPECT_GT(darkPixels(png, mid_x - 40, 0, mid_x + 40, f.top), 30);
  EXPECT_EQ(darkPixels(png, 0, 0, mid_x - 60, f.top), 0);
  EXPECT_EQ(darkPixels(bare, 0, 0, bare.width, findFrame(bare, wp::Rgb{64, 64, 64}).top), 0);
  // x label: below the tick labels (which end about 25 px below the frame), under the plot's
  // centre; without it nothing is drawn there.
  const Frame bf = findFrame(bare, wp::Rgb{64, 64, 64});
  EXPECT_GT(darkPixels(png, mid_x - 40, f.bottom + 28, mid_x + 40, png.height), 20);
  EXPECT_EQ(darkPixels(png, 0, f.bottom + 28, mid_x - 60, png.height), 0);
  EXPECT_EQ(darkPixels(bare, 0, bf.bottom + 28, bare.width, bare.height), 0);
  // y label: rotated, in the left edge band (the tick labels start right of it), level with the
  // plot's centre; without it the plot area starts further left.
  EXPECT_GT(darkPixels(png, 0, mid_y - 30, 30, mid_y + 30), 20);
  EXPECT_EQ(darkPixels(png, 0, f.top, 30, mid_y - 45), 0);  // "y label" is ~45 px long
  EXPECT_LT(bf.left, f.left - 15);
  // Tick labels: left of the frame, and below it.
  EXPECT_GT(darkPixels(png, 30, f.top, f.left - 6, f.bottom), 20);
  EXPECT_GT(darkPixels(png, f.left, f.bottom + 6, f.right, f.bottom + 25), 20);
}

TEST(PlotChart, LegendGoesToTheEmptyCorner) {
  // Data fills the top half: the legend goes to a bottom corner, with its swatch colour there.
  wp::Series s{"the series", {}, {}};
  for (int i = 0; i <= 200; ++i) {
    s.x.push_back(i * 0.005);
    s.y.push_back(0.75 + 0.2 * std::sin(i * 0.3));
  }
  s.color = wp::Rgb{0, 150, 0};
  wp::Chart chart{"", "", "", {s}};
  chart.y_range = wp::AxisRange{0.0, 1.0};
  const std::string path = outPath("legend.png");
  wp::writePng(path, chart, 600, 400);
  const DecodedPng png = readPng(path);
  const Frame f = findFrame(png, wp::Rgb{64, 64, 64});
  const int mid_y = (f.top + f.bottom) / 2;
  EXPECT_GT(countColor(png, *s.color, mid_y + 20, f.bottom), 20);  // the swatch
  // Legend text (dark) in the lower half, inside the frame.
  EXPECT_GT(darkPixels(png, f.left + 1, mid_y + 20, f.right, f.bottom), 50);
}
