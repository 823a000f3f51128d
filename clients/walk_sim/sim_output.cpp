// walk-sim output: table, JSON, plots (sim_output.hpp).
#include "sim_output.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "walk/plot/png_plot.hpp"

namespace walk::sim_tool {

void writeRunPlots(const std::string& path, const scenario::ScenarioRun& run) {
  const auto& log = run.log();
  std::vector<double> t(log.size());
  for (std::size_t i = 0; i < log.size(); ++i) t[i] = log[i].t_s;
  auto series = [&](const char* label, auto get) {
    plot::Series s{label, t, std::vector<double>(log.size())};
    for (std::size_t i = 0; i < log.size(); ++i) s.y[i] = get(log[i]);
    return s;
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  std::vector<plot::Chart> panels;
  const char* axis_names[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    plot::Chart c;
    c.title = run.scenario().name + ": COG and ZMP, " + axis_names[a];
    c.x_label = "t [s]";
    c.y_label = std::string(axis_names[a]) + " [m]";
    c.series.push_back(series("COG planned", [a](const scenario::CycleLog& l) { return l.p_WCogPlanned[a]; }));
    c.series.push_back(series("COG commanded", [a](const scenario::CycleLog& l) { return l.p_WCogCommanded[a]; }));
    c.series.push_back(series("COG estimated", [a](const scenario::CycleLog& l) { return l.p_WCogEstimated[a]; }));
    c.series.push_back(series("COG Bullet", [a](const scenario::CycleLog& l) { return l.p_WCogBullet[a]; }));
    if (a < 2) {
      c.series.push_back(series("ZMP reference", [a](const scenario::CycleLog& l) { return l.p_WZmpRef[a]; }));
      c.series.push_back(series("ZMP model", [a](const scenario::CycleLog& l) { return l.p_WZmpModel[a]; }));
      c.series.push_back(series("ZMP measured", [a, nan](const scenario::CycleLog& l) {
        return l.zmp_measured_valid ? l.p_WZmpMeasured[a] : nan;
      }));
    }
    c.series[1].dash = plot::Dash::dashed;
    panels.push_back(std::move(c));
  }
  plot::writePng(path, panels, 1200, 420);
}

void printTable(const std::vector<nlohmann::json>& reports) {
  std::printf("%-28s %-6s %-5s %9s %9s %9s %7s %6s  %s\n", "scenario", "robot", "pass", "goal [m]", "ZMP mean",
              "ZMP max", "x RT", "steps", "why");
  for (const auto& r : reports) {
    const bool has_outcome = r.contains("outcome");
    const double goal = has_outcome ? r["outcome"]["goal_distance_m"].get<double>() : NAN;
    const double zm = has_outcome ? r["outcome"]["mean_zmp_error_m"].get<double>() : NAN;
    const double zx = has_outcome ? r["outcome"]["max_zmp_error_m"].get<double>() : NAN;
    const double rt = r.contains("timing") ? r["timing"]["real_time_factor"].get<double>() : NAN;
    const int steps = r.contains("steps") ? r["steps"].get<int>() : 0;
    const bool pass = r["passed"].get<bool>();
    std::printf("%-28s %-6s %-5s %9.4f %9.4f %9.4f %7.1f %6d  %s\n", r["scenario"].get<std::string>().c_str(),
                r.value("robot", std::string("?")).c_str(), pass ? "PASS" : "FAIL", goal, zm, zx, rt, steps,
                pass ? "" : r["summary"].get<std::string>().c_str());
  }
}

void writeJson(const std::string& path, const nlohmann::json& j) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot write the report");
  out << j.dump(2) << "\n";
}

}  // namespace walk::sim_tool
