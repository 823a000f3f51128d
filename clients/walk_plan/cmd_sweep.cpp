// walk-plan sweep: tracking under COG-height change on the point-mass pendulum (Fig. 4-25).
//
//   walk-plan sweep --out DIR [--dt 0.005] [--max-accel 8] [--steps 8]
//
// Straight walking, c_z = 0.2 + 0.03 sin(w t) [m], w from the maximum c_z acceleration
// 0.03 w^2 = 0 .. max-accel. For each case: mean |true ZMP - reference| of LQSI (ZOH and
// triangular hold) and of the preview servo. Writes DIR/height_sweep.csv, DIR/height_sweep.png
// and DIR/ref_6mps2.csv (the 6 m/s^2 reference, an input for `walk-plan lqsi`); prints a table.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "command_registry.hpp"
#include "walk/lqsi/height_sweep.hpp"
#include "walk/plot/png_plot.hpp"

namespace {

using namespace walk::lqsi;

struct SweepOptions {
  std::string out_dir;
  double dt_s = 0.005;
  double max_accel_mps2 = 8.0;
  int steps = 8;
};

void writeReferenceCsv(const std::string& path, const ReferenceSamples& r) {
  std::ofstream f(path);
  if (!f) throw std::runtime_error(path + ": cannot open for writing");
  f << "t,zmp_x,zmp_y,zmp_z,cog_z\n";
  char line[256];
  for (std::size_t k = 0; k < r.size(); ++k) {
    std::snprintf(line, sizeof line, "%.17g,%.17g,%.17g,%.17g,%.17g\n", r.t_s[k], r.zmp_x_m[k],
                  r.zmp_y_m[k], r.zmp_z_m[k], r.cog_z_m[k]);
    f << line;
  }
}

void run(const SweepOptions& o) {
  std::filesystem::create_directories(o.out_dir);
  const std::string csv_path = o.out_dir + "/height_sweep.csv";
  std::ofstream csv(csv_path);
  if (!csv) throw std::runtime_error(csv_path + ": cannot open for writing");
  csv << "max_cog_z_accel_mps2,omega_rad_s,lqsi_zoh_mean_error_m,lqsi_triangular_mean_error_m,"
         "preview_mean_error_m\n";
  walk::plot::Series s_zoh{"LQSI (ZOH)", {}, {}}, s_tri{"LQSI (triangular hold)", {}, {}},
      s_prev{"preview (Kajita 2003)", {}, {}};
  std::printf("dt = %g s\n| max c_z accel [m/s^2] | w [rad/s] | LQSI ZOH [mm] | LQSI triangular [mm] "
              "| preview [mm] | LQSI / preview |\n|---|---|---|---|---|---|\n", o.dt_s);
  for (int i = 0; i <= o.steps; ++i) {
    HeightSweepCase c;
    c.max_cog_z_accel_mps2 = o.max_accel_mps2 * i / o.steps;
    c.dt_s = o.dt_s;
    const HeightSweepResult zoh = runHeightSweepCase(c);
    c.hold = Hold::triangular;
    const HeightSweepResult tri = runHeightSweepCase(c);
    char line[512];
    std::snprintf(line, sizeof line, "%.6g,%.6g,%.9g,%.9g,%.9g\n", c.max_cog_z_accel_mps2,
                  zoh.omega_rad_s, zoh.lqsi_mean_error_m, tri.lqsi_mean_error_m,
                  zoh.preview_mean_error_m);
    csv << line;
    std::printf("| %.2f | %.2f | %.4f | %.4f | %.3f | %.4f |\n", c.max_cog_z_accel_mps2,
                zoh.omega_rad_s, zoh.lqsi_mean_error_m * 1e3, tri.lqsi_mean_error_m * 1e3,
                zoh.preview_mean_error_m * 1e3, zoh.lqsi_mean_error_m / zoh.preview_mean_error_m);
    for (auto* s : {&s_zoh, &s_tri, &s_prev}) s->x.push_back(c.max_cog_z_accel_mps2);
    s_zoh.y.push_back(zoh.lqsi_mean_error_m * 1e3);
    s_tri.y.push_back(tri.lqsi_mean_error_m * 1e3);
    s_prev.y.push_back(zoh.preview_mean_error_m * 1e3);
  }
  for (auto* s : {&s_zoh, &s_tri, &s_prev}) s->style = walk::plot::Style::line_points;
  s_tri.dash = walk::plot::Dash::dashed;

  // time history at 6 m/s^2: lateral true ZMP of both planners against the reference
  HeightSweepCase c6;
  c6.max_cog_z_accel_mps2 = 6.0;
  c6.dt_s = o.dt_s;
  const ReferenceSamples ref = heightSweepReference(c6);
  writeReferenceCsv(o.out_dir + "/ref_6mps2.csv", ref);
  PlanOptions po;
  po.controller = PatternGenerator::lqsi;
  const PlanResult lqsi = planOffline(ref, po);
  po.controller = PatternGenerator::preview;
  const PlanResult prev = planOffline(ref, po);
  walk::plot::Chart history{"Lateral ZMP at max c_z acceleration 6 m/s^2 (dt " +
                                std::to_string(o.dt_s).substr(0, 5) + " s)",
                            "t [s]", "y [m]", {}};
  history.series.push_back({"reference", ref.t_s, ref.zmp_y_m});
  history.series.push_back({"true ZMP, LQSI", lqsi.t_s, lqsi.zmp_true_y_m});
  history.series.push_back({"true ZMP, preview", prev.t_s, prev.zmp_true_y_m});
  history.series[0].dash = walk::plot::Dash::dashed;
  walk::plot::Chart curve{"Mean |true ZMP - reference| vs max c_z acceleration (Fig. 4-25, point mass)",
                          "max c_z acceleration 0.03 w^2 [m/s^2]", "mean ZMP error [mm]",
                          {s_zoh, s_tri, s_prev}};
  const std::string png = o.out_dir + "/height_sweep.png";
  walk::plot::writePng(png, std::vector<walk::plot::Chart>{curve, history}, 1000, 450);
  std::cout << "wrote " << csv_path << ", " << png << ", " << o.out_dir << "/ref_6mps2.csv\n";
}

void setup(CLI::App& app) {
  auto opts = std::make_shared<SweepOptions>();
  CLI::App* sub = app.add_subcommand(
      "sweep", "LQSI vs preview under c_z = 0.2 + 0.03 sin(w t): ZMP error vs max c_z "
               "acceleration (Fig. 4-25), as CSV, PNG and a table");
  sub->add_option("--out", opts->out_dir, "Output directory")->required();
  sub->add_option("--dt", opts->dt_s, "Sample time [s]")->check(CLI::PositiveNumber)->capture_default_str();
  sub->add_option("--max-accel", opts->max_accel_mps2, "Largest max c_z acceleration [m/s^2]")
      ->check(CLI::Range(0.0, 9.5))
      ->capture_default_str();
  sub->add_option("--steps", opts->steps, "Number of intervals from 0 to --max-accel")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  sub->callback([opts] { run(*opts); });
}

walk::plan::CommandRegistration registration("sweep", setup);

}  // namespace
