// walk-sim: headless scenario runs in Bullet (issue 5).
//   walk-sim run SCENARIO.yaml... | --all [--out DIR] [--trajectory-hz HZ]
//                                                           pass/fail table, report.json (with each run's trajectory
//                                                           for walk-viewer --replay), <name>.png
//   walk-sim height-sweep --robot small [--out DIR] [--feedback full,zmp,open]
//                                                           the experiment of Fig. 4-25 (height_sweep.hpp)
//   walk-sim campaign FILE.yaml | --robot R --seed S --count N [--shard I/N] [--jobs J] [--out DIR]
//                                                           generated terrains (campaign.hpp)
//   walk-sim campaign-merge DIR... [--out DIR]              merge shard reports
// Exits non-zero when a scenario fails or a file is rejected.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "campaign.hpp"
#include "height_sweep.hpp"
#include "sim_output.hpp"
#include "trajectory.hpp"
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

int runScenarios(std::vector<std::string> files, bool all, const std::string& out_dir, bool plots, double trajectory_hz) {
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
      std::optional<walk::sim_tool::TrajectoryRecorder> trajectory;
      if (trajectory_hz > 0.0) trajectory.emplace(run, trajectory_hz);
      if (trajectory) trajectory->sample(run);
      while (run.step())
        if (trajectory) trajectory->sample(run);
      if (trajectory) trajectory->sample(run, true);
      const double wall = secondsSince(t1);
      r = walk::scenario::runReport(run, wall, setup);
      if (trajectory) r["trajectory"] = trajectory->toJson(run);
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
  double trajectory_hz = 0.0;
  run->add_option("--trajectory-hz", trajectory_hz,
                  "each run's trajectory in the report at this rate, for walk-viewer --replay (0: none)")
      ->capture_default_str();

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

  std::string campaign_file, campaign_out = "walk-sim-campaign", shard_text, write_dir;
  std::vector<std::string> campaign_robots;
  std::uint64_t campaign_seed = 1;
  int campaign_count = 0, jobs = 0, only_index = -1;
  CLI::App* camp = app.add_subcommand("campaign", "walk generated terrains (seeded), report pass rates, failures and charts");
  camp->add_option("file", campaign_file, "campaign file (YAML, docs/SCENARIOS.md); or --robot/--seed/--count");
  camp->add_option("--robot", campaign_robots, "robot(s) without a campaign file (repeat for several)");
  camp->add_option("--seed", campaign_seed, "campaign seed (without a file; default 1)");
  camp->add_option("--count", campaign_count, "number of runs (without a file)");
  camp->add_option("--shard", shard_text, "run shard I of N (I/N); default from SLURM_ARRAY_TASK_ID or JOB_COMPLETION_INDEX, else all local cores");
  camp->add_option("--jobs", jobs, "local worker processes without a shard (default: the cores)");
  camp->add_option("--index", only_index, "run only this index (with its plot)");
  camp->add_option("--write-scenarios", write_dir, "write every index's scenario YAML into this folder and exit");
  camp->add_option("--out", campaign_out, "output folder");
  std::vector<std::string> merge_dirs;
  std::string merge_out;
  CLI::App* merge = app.add_subcommand("campaign-merge", "merge campaign shard reports (missing / duplicated indices)");
  merge->add_option("dirs", merge_dirs, "folders with shard-*.json")->required();
  merge->add_option("--out", merge_out, "output folder (default: the first folder)");

  try {
    app.parse(argc, argv);
    if (camp->parsed()) {
      using namespace walk::sim_tool;
      CampaignSpec spec;
      if (!campaign_file.empty()) {
        if (!campaign_robots.empty() || campaign_count > 0)
          throw std::invalid_argument("campaign: give a campaign file or --robot/--count, not both");
        spec = loadCampaign(campaign_file);
      } else {
        if (campaign_robots.empty() || campaign_count < 1)
          throw std::invalid_argument("campaign: give a campaign file, or --robot R and --count N (>= 1)");
        for (const std::string& r : campaign_robots) walk::resolveRobotUrdf(r);  // a clear error for an unknown robot
        spec.robots = campaign_robots;
        spec.count = campaign_count;
        spec.seed = campaign_seed;
        spec.name = "campaign_s" + std::to_string(campaign_seed);
      }
      if (only_index >= spec.count) throw std::invalid_argument("campaign: --index " + std::to_string(only_index) +
                                                                " is not below the count " + std::to_string(spec.count));
      if (!write_dir.empty()) {
        fs::create_directories(write_dir);
        for (int i = 0; i < spec.count; ++i) {
          if (only_index >= 0 && i != only_index) continue;
          const auto g = campaignScenario(spec, i);
          std::ofstream((fs::path(write_dir) / (g.name + ".yaml")).string()) << g.yaml;
        }
        std::printf("wrote %d scenario(s) to %s\n", only_index >= 0 ? 1 : spec.count, write_dir.c_str());
        return 0;
      }
      if (only_index >= 0) {
        const auto g = campaignScenario(spec, only_index);
        fs::create_directories(campaign_out);
        std::ofstream((fs::path(campaign_out) / (g.name + ".yaml")).string()) << g.yaml;
        const nlohmann::json r = runCampaignIndex(spec, only_index, campaign_out, true);
        writeJson((fs::path(campaign_out) / ("run-" + std::to_string(only_index) + ".json")).string(), r);
        std::printf("%s\n", r.dump(2).c_str());
        return r["passed"].get<bool>() ? 0 : 1;
      }
      std::optional<Shard> shard;
      if (!shard_text.empty()) shard = parseShard(shard_text);
      else shard = shardFromEnvironment();
      if (shard) {
        std::printf("campaign %s: shard %d of %d (%s), %d runs in all\n", spec.name.c_str(), shard->index, shard->count,
                    shard->source.c_str(), spec.count);
        runShard(spec, *shard, campaign_out);
        return 0;  // a shard's failures are results; the merge reports them
      }
      return runLocal(spec, jobs, campaign_out);
    }
    if (merge->parsed()) return walk::sim_tool::mergeShards(merge_dirs, merge_out.empty() ? merge_dirs.front() : merge_out);
    if (run->parsed()) {
      if (trajectory_hz < 0.0) throw std::invalid_argument("--trajectory-hz must be >= 0");
      return runScenarios(files, all, out_dir, !no_plots, trajectory_hz);
    }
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
