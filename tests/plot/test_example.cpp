// Example images for looking at (written to <build>/plot_examples/): a COG/ZMP gait plot with
// three stacked panels and one dense single chart. The test checks they read back at their size.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>

#include "cairo_png.hpp"
#include "walk/plot/png_plot.hpp"

namespace wp = walk::plot;

namespace {

std::string examplePath(const std::string& name) {
  const auto dir = std::filesystem::path(WALK_BINARY_DIR) / "plot_examples";
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

// Synthetic gait-like sample data for the picture: a stepped ZMP reference, a measured ZMP with
// ripple and a dropout (NaN), and a smoothly swaying COG from a damped spring toward a moving
// target. It is not a model of the robot; it only exercises the plot features.
struct GaitSample {
  std::vector<double> t, zmp_ref_x, zmp_ref_y, zmp_x, zmp_y, cog_x, cog_y;
};

GaitSample makeGait() {
  GaitSample g;
  const double step_time_s = 0.6, step_length_m = 0.08, half_width_m = 0.045, dt_s = 0.005;
  const double tc = std::sqrt(0.25 / 9.81);  // pendulum time constant for z_c = 0.25 m
  double x = 0.0, vx = 0.0, y = 0.0, vy = 0.0;
  for (int k = 0; k <= 800; ++k) {
    const double t = k * dt_s;
    const int step = static_cast<int>(t / step_time_s);
    const double ref_x =
        step <= 0 ? 0.0 : std::min(step - 1, 5) * step_length_m + 0.5 * step_length_m;
    const double ref_y = (step == 0 || step > 6) ? 0.0 : (step % 2 ? half_width_m : -half_width_m);
    // The COG target leans toward the next step's side.
    const double next_y = (step + 1 > 6) ? 0.0 : ((step + 1) % 2 ? half_width_m : -half_width_m);
    const double phase = std::fmod(t, step_time_s) / step_time_s;
    const double zmp_x = ref_x + 0.004 * std::sin(40.0 * t);
    const double zmp_y = ref_y + 0.003 * std::sin(55.0 * t);
    const double target_y =
        0.35 * ref_y * std::cos(std::numbers::pi * phase) + 0.1 * next_y * phase;
    vy += ((y - zmp_y) / (tc * tc) * 0.02 - 30.0 * (y - target_y) - 9.0 * vy) * dt_s;
    y += vy * dt_s;
    vx += (-25.0 * (x - (ref_x + 0.3 * step_length_m * phase)) - 10.0 * vx) * dt_s;
    x += vx * dt_s;
    g.t.push_back(t);
    g.zmp_ref_x.push_back(ref_x);
    g.zmp_ref_y.push_back(ref_y);
    g.zmp_x.push_back(zmp_x);
    g.zmp_y.push_back(zmp_y);
    g.cog_x.push_back(x);
    g.cog_y.push_back(y);
  }
  // Dropout of 30 samples: the measured ZMP is NaN there and is drawn with a gap.
  for (std::size_t i = 300; i < 330; ++i) g.zmp_x[i] = g.zmp_y[i] = std::nan("");
  return g;
}

}  // namespace

TEST(PlotExample, GaitPanels) {
  const GaitSample g = makeGait();
  wp::Series ref_x{"ZMP reference", g.t, g.zmp_ref_x};
  ref_x.dash = wp::Dash::dashed;
  ref_x.color = wp::Rgb{90, 90, 90};
  wp::Series ref_y{"ZMP reference", g.t, g.zmp_ref_y};
  ref_y.dash = wp::Dash::dashed;
  ref_y.color = ref_x.color;

  wp::Chart sagittal{"Sagittal: COG and ZMP x (synthetic data)", "", "x [m]",
                     {ref_x, {"ZMP measured", g.t, g.zmp_x}, {"COG", g.t, g.cog_x}}};
  wp::Chart lateral{"Lateral: COG and ZMP y (synthetic data)", "t [s]", "y [m]",
                    {ref_y, {"ZMP measured", g.t, g.zmp_y}, {"COG", g.t, g.cog_y}}};

  // A sweep curve: tracking error against step time (sample numbers).
  wp::Series err{"max |ZMP error|", {}, {}}, err2{"RMS ZMP error", {}, {}};
  for (double st = 0.3; st <= 1.2001; st += 0.05) {
    err.x.push_back(st);
    err.y.push_back(0.004 + 0.02 * std::exp(-6.0 * (st - 0.3)) + 0.002 * st);
    err2.x.push_back(st);
    err2.y.push_back(0.5 * err.y.back() + 0.0005 * std::sin(9 * st));
  }
  err.style = wp::Style::line_points;
  err2.style = wp::Style::line_points;
  err2.dash = wp::Dash::dotted;
  wp::Chart sweep{"Sweep: ZMP error vs step time (synthetic data)", "step time [s]", "error [m]",
                  {err, err2}};

  const std::string path = examplePath("gait_cog_zmp.png");
  wp::writePng(path, std::vector<wp::Chart>{sagittal, lateral, sweep}, 1000, 380);
  const auto png = walk::plot::test::readPng(path);
  EXPECT_EQ(png.width, 1000);
  EXPECT_EQ(png.height, 3 * 380);
}

TEST(PlotExample, DenseSingleChart) {
  wp::Chart chart{
      "Five series, 5000 points each (synthetic data)", "t [s]", "joint angle [rad]", {}};
  const char* names[] = {"hip pitch", "knee pitch", "ankle pitch", "hip roll", "ankle roll"};
  for (int s = 0; s < 5; ++s) {
    wp::Series series{names[s], {}, {}};
    for (int i = 0; i < 5000; ++i) {
      const double t = i * 0.002;
      series.x.push_back(t);
      series.y.push_back(0.4 * std::sin(2.0 * std::numbers::pi * 0.8 * t + s) *
                             std::exp(-0.05 * s * t) +
                         0.1 * s - 0.2 + 0.02 * std::sin(37.0 * t * (s + 1)));
    }
    chart.series.push_back(std::move(series));
  }
  const std::string path = examplePath("dense_single.png");
  wp::writePng(path, chart);
  EXPECT_EQ(walk::plot::test::readPng(path).width, 1000);
}
