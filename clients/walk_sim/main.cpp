// walk-sim: headless scenario runs in Bullet (issue 5).
//   walk-sim run SCENARIO.yaml... | --all [--out DIR]     pass/fail table, report.json, <name>.png
//   walk-sim height-sweep --robot small [--out DIR] [--feedback full,zmp,open]
//                                                           the experiment of Fig. 4-25 (height_sweep.hpp)
// Exits non-zero when a scenario fails or a file is rejected.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "height_sweep.hpp"
#include "sim_output.hpp"
#include "walk/plot/png_plot.hpp"
#include "walk/model/urdf_loader.hpp"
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
      r = walk::scenario::failedRunReport(fs::path(f).stem().string(), f, robot, e.what());
    }
    all_passed = all_passed && r["passed"].get<bool>();
    reports.push_back(r);
  }
  std::printf("\n");
  walk::sim_tool::printTable(reports);
  const std::string json_path = (fs::path(out_dir) / "report.json").string();
  walk::scenario::writeSuiteReport(json_path, reports);
  std::printf("\nreport: %s%s\n", json_path.c_str(), plots ? (", plots: " + out_dir + "/<scenario>.png").c_str() : "");
  return all_passed ? 0 : 1;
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
  walk::sim_tool::SweepSettings sweep_settings;
  std::vector<std::string> variants{"full", "zmp", "open"};
  CLI::App* sweep = app.add_subcommand("height-sweep", "raise the max c_z acceleration until the robot falls (Fig. 4-25), LQSI vs preview");
  CLI::Option* robot_option =
      sweep->add_option("--robot", robot, "a shipped robot's name or a URDF path (default small)");
  sweep->add_option("--scenario", base_file,
                    "base scenario (default scenarios/<robot>_height_sweep.yaml; with a URDF path for --robot, give one: "
                    "its robot is replaced by --robot)");
  sweep->add_option("--from", sweep_settings.from_mps2, "first max acceleration [m/s^2]");
  sweep->add_option("--to", sweep_settings.to_mps2, "last max acceleration [m/s^2]");
  sweep->add_option("--step", sweep_settings.step_mps2, "increment [m/s^2]");
  sweep->add_option("--refine", sweep_settings.refine, "bisections between the last walked and the first failed acceleration");
  sweep->add_option("--feedback", variants,
                    "feedback variants: full (ZMP feedback + stabiliser), zmp (ZMP feedback only, Fig. 4-5), open (pattern only)")
      ->delimiter(',');
  sweep->add_option("--out", sweep_out, "output folder");

  try {
    app.parse(argc, argv);
    if (run->parsed()) return runScenarios(files, all, out_dir, !no_plots);
    if (sweep->parsed()) {
      if (base_file.empty()) {
        if (walk::isUrdfPath(robot))
          throw std::invalid_argument("height-sweep: --robot '" + robot + "' is a URDF path: give the base scenario with --scenario");
        base_file = walk::scenario::scenarioDir() + "/" + robot + "_height_sweep.yaml";
      }
      for (const std::string& v : variants) sweep_settings.variants.push_back(walk::sim_tool::feedbackVariant(v));
      walk::scenario::Scenario base = walk::scenario::loadScenario(base_file);
      if (robot_option->count() > 0) {
        walk::resolveRobotUrdf(robot);   // a clear error for an unknown robot
        base.robot = walk::isUrdfPath(robot) ? walk::absoluteRobotPath(robot, "") : robot;
      }
      walk::sim_tool::runHeightSweep(base, base_file, sweep_settings, sweep_out);
      return 0;
    }
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "walk-sim: error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
