// Benchmarks of the scenario area: the route planner (the server calls it for route requests and
// re-plans) and whole scenario runs in Bullet (real-time factor).
#include <benchmark/benchmark.h>

#include <cmath>
#include <numbers>

#include "walk/gait/gait_limits.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/scenario/route_planner.hpp"
#include "walk/scenario/scenario_run.hpp"

#include "bench_gait_limits.hpp"

namespace {

using walk::scenario::RoutePlanner;
using walk::scenario::RouteRequest;
using walk::scenario::Waypoint;

using walk::bench::limitsOf;

std::array<walk::gait::FootPlacement, 2> feetAt(double x, double separation) {
  return {walk::gait::FootPlacement{x, separation / 2, 0.0, 0.0}, walk::gait::FootPlacement{x, -separation / 2, 0.0, 0.0}};
}

void runPlanner(benchmark::State& state, const std::string& robot, const walk::terrain::Terrain& terrain,
                const std::vector<Waypoint>& wps, double x0) {
  const RoutePlanner planner(limitsOf(robot));
  RouteRequest req;
  req.feet = feetAt(x0, planner.resolveLimits({}).foot_separation_m);
  req.waypoints = wps;
  std::vector<walk::gait::FootstepPlanStep> steps;
  steps.reserve(1024);
  for (auto _ : state) {
    planner.plan(req, terrain, steps);
    benchmark::DoNotOptimize(steps.data());
  }
  state.counters["footsteps"] = static_cast<double>(steps.size());
}

// Small robot, 1 m straight ahead on flat ground (20 increments + closing).
void BM_RoutePlanSmallFlat1m(benchmark::State& state) {
  runPlanner(state, "small", walk::terrain::Terrain(), {{1.0, 0.0, 0.0}}, 0.0);
}
BENCHMARK(BM_RoutePlanSmallFlat1m)->Unit(benchmark::kMicrosecond);

// Small robot over the three 3 cm stairs up and down (footholds shifted off the edges).
void BM_RoutePlanSmallStairs(benchmark::State& state) {
  walk::terrain::Terrain t;
  const double xs[5] = {0.225, 0.345, 0.465, 0.585, 0.705}, hs[5] = {0.03, 0.06, 0.09, 0.06, 0.03};
  for (int i = 0; i < 5; ++i) {
    t.add(walk::terrain::TerrainObject::box("s" + std::to_string(i), {xs[i], 0.0, hs[i] / 2}, {0.12, 0.32, hs[i]}));
  }
  runPlanner(state, "small", t, {{0.95, 0.0, 0.0}}, 0.05);
}
BENCHMARK(BM_RoutePlanSmallStairs)->Unit(benchmark::kMicrosecond);

// Adult robot, three waypoints with turns (turn, walk, turn per waypoint).
void BM_RoutePlanAdultTurns(benchmark::State& state) {
  runPlanner(state, "adult", walk::terrain::Terrain(),
             {{1.0, 0.0, 0.0}, {1.0, 1.0, std::numbers::pi / 2}, {0.0, 1.0, std::numbers::pi}}, 0.0);
}
BENCHMARK(BM_RoutePlanAdultTurns)->Unit(benchmark::kMicrosecond);

// A whole scenario stepped in Bullet with the closed-loop controller (construction, i.e. gait,
// IK of the whole plan and the world, excluded). sim_s_per_wall_s = simulated seconds per
// wall-clock second (the real-time factor, wall time: UseRealTime); the run ends at the end of
// settling or at a fall.
void runScenario(benchmark::State& state, const std::string& file) {
  const walk::scenario::Scenario s = walk::scenario::loadScenario(walk::scenario::scenarioDir() + "/" + file);
  walk::scenario::RunOptions ro;
  ro.log = false;
  double sim_s = 0.0;
  bool fell = false;
  for (auto _ : state) {
    state.PauseTiming();
    walk::scenario::ScenarioRun run(s, ro);
    state.ResumeTiming();
    run.runToEnd();
    state.PauseTiming();
    sim_s = run.time();
    fell = run.outcome().fell;
    state.ResumeTiming();
  }
  state.counters["sim_s"] = sim_s;
  state.counters["fell"] = fell ? 1.0 : 0.0;
  state.counters["sim_s_per_wall_s"] = benchmark::Counter(sim_s * static_cast<double>(state.iterations()),
                                                          benchmark::Counter::kIsRate);
}

void BM_ScenarioSmallFlat10(benchmark::State& state) { runScenario(state, "small_flat_10.yaml"); }
BENCHMARK(BM_ScenarioSmallFlat10)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

void BM_ScenarioAdultFlat10(benchmark::State& state) { runScenario(state, "adult_flat_10.yaml"); }
BENCHMARK(BM_ScenarioAdultFlat10)->Unit(benchmark::kMillisecond)->Iterations(1)->UseRealTime();

}  // namespace
