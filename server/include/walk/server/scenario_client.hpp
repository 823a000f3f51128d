#pragma once
// Runs one scenario on a server over DDS (what walk-scenarios does per scenario): load it by name,
// "run" its plan or route, follow the walking status until the walk ends (completed, fell,
// failed), keep stepping the server's simulated time for the scenario's settle_s, and measure the
// outcome from what the server published: the final feet (state topic, measured soles), the fall,
// the ZMP error statistics of the walk (walking status), then check the scenario's expectations
// (walk::scenario::checkExpectations).
#include <string>
#include <vector>

#include "walk/scenario/expectations.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/server/client.hpp"

namespace walk::server {

struct ScenarioOverDds {
  std::string name;
  bool rejected = false;           // the server refused the load or the run
  std::string error;               // its reason, or a timeout
  scenario::RunOutcome outcome;
  scenario::Verdict verdict;
  double wall_time_s = 0.0;
  int steps_completed = 0;
  std::vector<double> replan_latencies_s;
  // State samples seen (a subset of the cycles: the state topic is best effort, keep last 1).
  std::vector<double> t_s;
  std::vector<Eigen::Vector3d> cog_planned, cog_actual, zmp_ref, zmp_measured;
  bool passed() const { return !rejected && verdict.passed; }
};

// The goal a run is checked against, as ScenarioRun: expect.goal, else the route's last waypoint,
// else the middle of the plan's final feet.
scenario::Waypoint scenarioGoal(const scenario::Scenario& s);

// `name`: as the server resolves it (scenarios/<name>.yaml). timeout_s: wall time for the run.
ScenarioOverDds runScenarioOverDds(Client& client, const scenario::Scenario& s, const std::string& name, double timeout_s);

// Writes `<dir>/<name>.png`: COG (planned, actual) and ZMP (reference, measured) x and y vs time.
void writeScenarioPlot(const ScenarioOverDds& run, const std::string& path);

}  // namespace walk::server
