// walk-plan gains: LQSI preview gains under COG-height change (Fig. 4-8) against the preview
// gains of section 4.3 (4-19) at constant height.
//
//   walk-plan gains --out DIR [--dt 0.005]
//
// c_z = 0.2 + 0.03 sin(w t) with w = 0, 10, 16.33 rad/s (max c_z acceleration 0, 3, 8 m/s^2),
// gains f_j of the first stage of a 2.5 s horizon, j T up to 2 s. Writes DIR/preview_gains.csv
// and DIR/preview_gains.png and prints where each curve falls below 1 % of its first gain.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <stdexcept>

#include "command_registry.hpp"
#include "walk/lqsi/lqsi_controller.hpp"
#include "walk/lqsi/pendulum_preview_gains.hpp"
#include "walk/plot/png_plot.hpp"

namespace {

using namespace walk::lqsi;

struct GainsOptions {
  std::string out_dir;
  double dt_s = 0.005;
};

// Preview time [s] after which |f_j| stays below 1 % of |f_1|.
double settleTime(const std::vector<double>& f, double dt) {
  for (std::size_t j = f.size(); j-- > 0;) {
    if (std::abs(f[j]) >= 0.01 * std::abs(f[0])) return static_cast<double>(j + 1) * dt;
  }
  return 0.0;
}

void run(const GainsOptions& o) {
  std::filesystem::create_directories(o.out_dir);
  const double T = o.dt_s;
  const int horizon = static_cast<int>(std::lround(2.5 / T));
  const int count = static_cast<int>(std::lround(2.0 / T));
  std::vector<double> t(static_cast<std::size_t>(count));
  for (int j = 0; j < count; ++j) t[static_cast<std::size_t>(j)] = (j + 1) * T;
  walk::plot::Chart chart{"Preview gains f_j of LQSI vs max c_z acceleration (Fig. 4-8)",
                          "preview time j T [s]", "f_j", {}};
  std::vector<std::vector<double>> columns;
  std::vector<std::string> names;
  for (double w : {0.0, 10.0, 16.33}) {
    std::vector<double> rx(horizon + 1, 0.0), cz(horizon + 1), pz(horizon + 1, 0.0);
    for (int k = 0; k <= horizon; ++k) cz[k] = 0.2 + 0.03 * std::sin(w * k * T);
    LqsiParams p;
    p.dt_s = T;
    LqsiController c(p, horizon);
    c.plan(Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), ReferenceWindow{rx, rx, cz, pz});
    std::vector<double> f(static_cast<std::size_t>(count));
    c.previewGains(0, f);
    char label[96];
    std::snprintf(label, sizeof label, "LQSI, w = %.2f rad/s (max c_z accel %.1f m/s^2)", w,
                  0.03 * w * w);
    std::printf("%-52s f_1 = %.6g, below 1%% of f_1 after %.3f s\n", label, f[0], settleTime(f, T));
    chart.series.push_back({label, t, f});
    columns.push_back(f);
    names.push_back("lqsi_w" + std::to_string(static_cast<int>(std::lround(w * 100))) + "e-2");
  }
  const PendulumPreviewGains ref = pendulumPreviewGains(9.81 / 0.2, T, 1e6, 1e-3, count);
  std::printf("%-52s f_1 = %.6g, below 1%% of f_1 after %.3f s\n",
              "preview (4-19), z_c = 0.2 m", ref.f[0], settleTime(ref.f, T));
  chart.series.push_back({"preview controller (4-19), z_c = 0.2 m", t, ref.f});
  chart.series.back().dash = walk::plot::Dash::dashed;
  columns.push_back(ref.f);
  names.push_back("preview_4_19");

  const std::string csv_path = o.out_dir + "/preview_gains.csv";
  std::ofstream csv(csv_path);
  if (!csv) throw std::runtime_error(csv_path + ": cannot open for writing");
  csv << "preview_time_s";
  for (const auto& n : names) csv << ',' << n;
  csv << '\n';
  char buf[64];
  for (int j = 0; j < count; ++j) {
    std::snprintf(buf, sizeof buf, "%.6g", t[static_cast<std::size_t>(j)]);
    csv << buf;
    for (const auto& col : columns) {
      std::snprintf(buf, sizeof buf, ",%.12g", col[static_cast<std::size_t>(j)]);
      csv << buf;
    }
    csv << '\n';
  }
  const std::string png = o.out_dir + "/preview_gains.png";
  walk::plot::Chart tail = chart;  // the same curves from j = 2, where the tails are visible
  tail.title = "The same from j = 2 (f_1 is off scale)";
  for (auto& series : tail.series) {
    series.x.erase(series.x.begin());
    series.y.erase(series.y.begin());
  }
  tail.legend = false;
  walk::plot::writePng(png, std::vector<walk::plot::Chart>{chart, tail}, 1000, 420);
  std::cout << "wrote " << csv_path << ", " << png << "\n";
}

void setup(CLI::App& app) {
  auto opts = std::make_shared<GainsOptions>();
  CLI::App* sub = app.add_subcommand(
      "gains", "LQSI preview gains under COG-height change vs the constant-height preview "
               "gains (Fig. 4-8), as CSV and PNG");
  sub->add_option("--out", opts->out_dir, "Output directory")->required();
  sub->add_option("--dt", opts->dt_s, "Sample time [s]")->check(CLI::PositiveNumber)->capture_default_str();
  sub->callback([opts] { run(*opts); });
}

walk::plan::CommandRegistration registration("gains", setup);

}  // namespace
