// walk-sim: headless scenario runs in Bullet (issue 5).
//   walk-sim run SCENARIO.yaml... | --all [--out DIR]     pass/fail table, report.json, <name>.png
//   walk-sim height-sweep --robot small [--out DIR]        the experiment of Fig. 4-25
// Exits non-zero when a scenario fails or a file is rejected.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "sim_output.hpp"
#include "walk/plot/png_plot.hpp"
#include "walk/scenario/report.hpp"

namespace fs = std::filesystem;
using walk::scenario::Scenario;
using walk::scenario::ScenarioRun;

namespace {

double secondsSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int runScenarios(std::vector<std::string> files, bool all, const std::string& out_dir, bool plots) {
  if (all) {
    const auto shipped = walk::scenario::listScenarioFiles(walk::scenario::scenarioDir());
    files.insert(files.end(), shipped.begin(), shipped.end());
  }
  if (files.empty()) throw std::invalid_argument("no scenario given (name files or use --all)");
  fs::create_directories(out_dir);
  std::vector<nlohmann::json> reports;
  bool all_passed = true;
  for (const std::string& f : files) {
    nlohmann::json r;
    std::string robot = "?";
    try {
      const Scenario s = walk::scenario::loadScenario(f);
      robot = s.robot;
      std::printf("running %s (%s) ...\n", s.name.c_str(), s.robot.c_str());
      std::fflush(stdout);
      const auto t0 = std::chrono::steady_clock::now();
      ScenarioRun run(s);
      const double setup = secondsSince(t0);
      const auto t1 = std::chrono::steady_clock::now();
      run.runToEnd();
      const double wall = secondsSince(t1);
      r = walk::scenario::runReport(run, wall, setup);
      if (plots) {
        const std::string png = (fs::path(out_dir) / (s.name + ".png")).string();
        walk::sim_tool::writeRunPlots(png, run);
        r["plot"] = png;
      }
    } catch (const std::exception& e) {
      r = {{"scenario", fs::path(f).stem().string()}, {"source", f}, {"robot", robot}, {"passed", false},
           {"summary", e.what()}};
    }
    all_passed = all_passed && r["passed"].get<bool>();
    reports.push_back(r);
  }
  std::printf("\n");
  walk::sim_tool::printTable(reports);
  const std::string json_path = (fs::path(out_dir) / "report.json").string();
  walk::sim_tool::writeJson(json_path, nlohmann::json{{"runs", reports}, {"passed", all_passed}});
  std::printf("\nreport: %s%s\n", json_path.c_str(), plots ? (", plots: " + out_dir + "/<scenario>.png").c_str() : "");
  return all_passed ? 0 : 1;
}

struct SweepPoint {
  double accel = 0.0, actual_accel = 0.0, mean_zmp = 0.0;
  bool fell = false, ok = false;
  std::string why;
};

int heightSweep(const std::string& robot, std::string base_file, const std::string& out_dir, double from, double to,
                double step) {
  if (!(step > 0.0) || !(to >= from) || !(from > 0.0)) {
    throw std::invalid_argument("height-sweep: need 0 < --from <= --to and --step > 0");
  }
  if (base_file.empty()) base_file = walk::scenario::scenarioDir() + "/" + robot + "_height_sweep.yaml";
  const Scenario base = walk::scenario::loadScenario(base_file);
  if (!base.height_sweep) throw std::invalid_argument(base_file + ": the scenario has no 'height_sweep'");
  fs::create_directories(out_dir);
  nlohmann::json j{{"robot", base.robot}, {"scenario", base_file}};
  std::vector<walk::plot::Series> curves;
  double limits[2] = {0.0, 0.0};
  const walk::scenario::Pattern patterns[2] = {walk::scenario::Pattern::lqsi, walk::scenario::Pattern::preview};
  for (int p = 0; p < 2; ++p) {
    const char* name = walk::scenario::patternName(patterns[p]);
    walk::plot::Series curve{name, {}, {}};
    curve.style = walk::plot::Style::line_points;
    nlohmann::json points = nlohmann::json::array();
    for (double a = from; a <= to + 1e-9; a += step) {
      Scenario s = base;
      s.height_sweep->max_accel_mps2 = a;
      SweepPoint pt;
      pt.accel = a;
      try {
        walk::scenario::RunOptions ro;
        ro.pattern = patterns[p];
        ro.log = false;
        ScenarioRun run(s, ro);
        pt.actual_accel = run.maxCogZAccel_mps2();
        run.runToEnd();
        const auto o = run.outcome();
        pt.fell = o.fell;
        pt.ok = !o.fell && o.completed && !o.controller_failed;
        pt.mean_zmp = o.zmp_error.mean_m();
        pt.why = o.fell ? o.fall_description : (o.controller_failed ? o.controller_error : "");
      } catch (const std::exception& e) {
        pt.ok = false;
        pt.why = e.what();
      }
      std::printf("%-8s max c_z accel %6.2f m/s^2 (gait %6.2f): %s  mean ZMP error %.4f m %s\n", name, a,
                  pt.actual_accel, pt.ok ? "ok  " : "FAIL", pt.mean_zmp, pt.why.c_str());
      std::fflush(stdout);
      points.push_back({{"max_accel_mps2", a}, {"gait_max_accel_mps2", pt.actual_accel}, {"ok", pt.ok},
                        {"fell", pt.fell}, {"mean_zmp_error_m", pt.mean_zmp}, {"why", pt.why}});
      if (!pt.ok) break;
      limits[p] = a;
      curve.x.push_back(a);
      curve.y.push_back(pt.mean_zmp);
    }
    j[name] = {{"points", points}, {"limit_mps2", limits[p]}};
    curves.push_back(curve);
  }
  const double ratio = limits[1] > 0 ? limits[0] / limits[1] : 0.0;
  j["lqsi_over_preview"] = ratio;
  std::printf("\nlimit (highest max c_z acceleration walked without a fall): LQSI %.2f m/s^2, preview %.2f m/s^2",
              limits[0], limits[1]);
  if (limits[1] > 0) std::printf(" (LQSI / preview = %.2f)", ratio);
  std::printf("\n");
  const std::string png = (fs::path(out_dir) / (base.robot + "_height_sweep.png")).string();
  walk::plot::writePng(png, walk::plot::Chart{base.robot + " robot: mean measured ZMP error vs max c_z acceleration (4-59)",
                                              "max c_z acceleration A w^2 [m/s^2]", "mean |ZMP measured - ref| [m]",
                                              curves});
  const std::string json_path = (fs::path(out_dir) / (base.robot + "_height_sweep.json")).string();
  walk::sim_tool::writeJson(json_path, j);
  std::printf("report: %s, plot: %s\n", json_path.c_str(), png.c_str());
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"walk-sim: headless scenario runs in Bullet (issue 5)"};
  app.require_subcommand(1);

  std::vector<std::string> files;
  bool all = false, no_plots = false;
  std::string out_dir = "walk-sim-out";
  CLI::App* run = app.add_subcommand("run", "run scenarios, check their expectations, write report.json and plots");
  run->add_option("scenarios", files, "scenario files (YAML)");
  run->add_flag("--all", all, "every scenarios/*.yaml");
  run->add_option("--out", out_dir, "output folder");
  run->add_flag("--no-plots", no_plots, "skip the PNG plots");

  std::string robot = "small", base_file, sweep_out = "walk-sim-out";
  double from = 1.0, to = 16.0, step = 1.0;
  CLI::App* sweep = app.add_subcommand("height-sweep", "raise the max c_z acceleration until the robot falls (Fig. 4-25), LQSI vs preview");
  sweep->add_option("--robot", robot, "small or adult")->check(CLI::IsMember({"small", "adult"}));
  sweep->add_option("--scenario", base_file, "base scenario (default scenarios/<robot>_height_sweep.yaml)");
  sweep->add_option("--from", from, "first max acceleration [m/s^2]");
  sweep->add_option("--to", to, "last max acceleration [m/s^2]");
  sweep->add_option("--step", step, "increment [m/s^2]");
  sweep->add_option("--out", sweep_out, "output folder");

  try {
    app.parse(argc, argv);
    if (run->parsed()) return runScenarios(files, all, out_dir, !no_plots);
    if (sweep->parsed()) return heightSweep(robot, base_file, sweep_out, from, to, step);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "walk-sim: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
