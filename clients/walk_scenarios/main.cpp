// walk-scenarios [NAMES...] [--out DIR]: runs scenarios over DDS on a walk-server it starts
// itself (lockstep clock, one server per robot model, unique robot name and domain id, loopback
// only), checks each scenario's expectations, prints a pass/fail table, writes DIR/report.json and
// DIR/<scenario>.png, and exits 1 when any scenario fails (2 on bad arguments or no server). The
// server child is stopped at the end and dies with this process (docs/SERVER.md).
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <cstdio>
#include <filesystem>
#include <map>
#include <unistd.h>

#include "walk/scenario/report.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/server/client.hpp"
#include "walk/server/dds_domain.hpp"
#include "walk/server/scenario_client.hpp"
#include "walk/server/server_process.hpp"

namespace fs = std::filesystem;
using namespace walk;

int main(int argc, char** argv) {
  std::vector<std::string> names;
  std::string out_dir = "walk-scenarios-out", server_exe, scenarios_dir = scenario::scenarioDir();
  double timeout_s = 300.0;
  bool plots = true;
  CLI::App app{"walk-scenarios: run scenarios over DDS on a lockstep walk-server and check their expectations"};
  app.add_option("names", names, "scenario names (scenarios/<name>.yaml); default: all");
  app.add_option("--out", out_dir, "output folder (report.json, <scenario>.png)")->capture_default_str();
  app.add_option("--server", server_exe, "walk-server executable (default: the one built with this tree)");
  app.add_option("--scenarios-dir", scenarios_dir, "scenario folder")->capture_default_str();
  app.add_option("--timeout", timeout_s, "wall-time limit per scenario [s]")->capture_default_str();
  app.add_flag("!--no-plots", plots, "do not write plots");
  CLI11_PARSE(app, argc, argv);
  if (server_exe.empty()) server_exe = server::defaultServerExecutable(argv[0]);

  if (names.empty())
    for (const auto& f : scenario::listScenarioFiles(scenarios_dir)) names.push_back(fs::path(f).stem().string());
  // Parse every scenario first (client side: expectations, robot, settle time).
  struct Item {
    std::string name;
    std::optional<scenario::Scenario> s;
    std::string error;
  };
  std::vector<Item> items;
  for (const auto& n : names) {
    Item it{n, std::nullopt, ""};
    try {
      it.s = scenario::loadScenario((fs::path(scenarios_dir) / (n + ".yaml")).string());
    } catch (const std::exception& e) {
      it.error = e.what();
    }
    items.push_back(std::move(it));
  }
  fs::create_directories(out_dir);
  const std::uint32_t domain = 1 + static_cast<std::uint32_t>(getpid() % 200);
  std::map<std::string, server::ScenarioOverDds> results;
  bool any_failed = false;
  std::map<std::string, std::vector<const Item*>> by_robot;
  for (const auto& it : items) {
    if (it.s) by_robot[it.s->robot].push_back(&it);
    else any_failed = true;
  }
  for (const auto& [robot, list] : by_robot) {
    const std::string name = server::uniqueRobotName("scen_" + robot);
    std::unique_ptr<server::ServerProcess> proc;
    try {
      proc = std::make_unique<server::ServerProcess>(
          server_exe, std::vector<std::string>{"--robot", name, "--domain", std::to_string(domain), "--model", robot,
                                               "--clock", "lockstep", "--scenarios-dir", scenarios_dir});
    } catch (const std::exception& e) {
      std::fprintf(stderr, "walk-scenarios: %s\n", e.what());
      return 2;
    }
    server::ClientOptions co;
    co.robot = name;
    co.domain_id = domain;
    co.client_id = "walk-scenarios";
    server::Client client(co);
    if (!client.waitForServer(30.0)) {
      std::fprintf(stderr, "walk-scenarios: the %s walk-server did not come up within 30 s\n", robot.c_str());
      return 2;
    }
    for (const Item* it : list) {
      std::fprintf(stderr, "walk-scenarios: %s ...\n", it->name.c_str());
      auto r = server::runScenarioOverDds(client, *it->s, it->name, timeout_s);
      if (!r.passed()) any_failed = true;
      if (plots && !r.t_s.empty()) {
        try {
          server::writeScenarioPlot(r, (fs::path(out_dir) / (it->name + ".png")).string());
        } catch (const std::exception& e) {
          std::fprintf(stderr, "walk-scenarios: plot of %s: %s\n", it->name.c_str(), e.what());
        }
      }
      results.emplace(it->name, std::move(r));
    }
    proc->stop();
  }

  // Table and report (the headless runner's report format, scenario/report.hpp, plus the DDS fields).
  std::vector<nlohmann::json> report;
  std::printf("%-28s %-6s %-6s %10s %12s %11s %6s %8s  %s\n", "scenario", "robot", "result", "goal [m]", "mean ZMP [m]",
              "max ZMP [m]", "steps", "wall [s]", "failed checks");
  for (const auto& it : items) {
    const std::string source = (fs::path(scenarios_dir) / (it.name + ".yaml")).string();
    if (!it.s) {
      std::printf("%-28s %-6s %-6s  %s\n", it.name.c_str(), "-", "ERROR", it.error.c_str());
      report.push_back(scenario::failedRunReport(it.name, source, "?", it.error));
      continue;
    }
    const auto& r = results.at(it.name);
    const double goal = (r.outcome.final_feet_middle - Eigen::Vector2d(r.outcome.goal.x_m, r.outcome.goal.y_m)).norm();
    std::string failed = r.rejected ? r.error : (r.verdict.passed ? "" : r.verdict.summary());
    if (!r.error.empty() && !r.rejected) failed += (failed.empty() ? "" : "; ") + r.error;
    std::printf("%-28s %-6s %-6s %10.3f %12.4f %11.4f %6d %8.1f  %s\n", it.name.c_str(), it.s->robot.c_str(),
                r.passed() ? "pass" : "FAIL", goal, r.outcome.zmp_error.mean_m(), r.outcome.zmp_error.max_m(),
                r.steps_completed, r.wall_time_s, failed.c_str());
    nlohmann::json j = scenario::scenarioReport(it.name, *it.s, r.verdict, r.outcome, r.wall_time_s);
    j["passed"] = r.passed();
    if (!failed.empty()) j["summary"] = failed;
    j["rejected"] = r.rejected;
    j["error"] = r.error;
    j["steps_completed"] = r.steps_completed;
    j["replan_latencies_s"] = r.replan_latencies_s;
    report.push_back(std::move(j));
  }
  const fs::path report_path = fs::path(out_dir) / "report.json";
  try {
    scenario::writeSuiteReport(report_path.string(), report);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walk-scenarios: %s\n", e.what());
    return 2;
  }
  std::printf("report: %s%s\n", report_path.c_str(), plots ? "; plots: <out>/<scenario>.png" : "");
  return any_failed ? 1 : 0;
}
