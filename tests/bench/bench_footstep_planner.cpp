// Footstep planning (issue 17): a 5 m route over 20 random obstacles (seeded), planned by the
// route planner (motion primitives, the footstep search where they fail).
//   FootstepPlan5mRandom20/<robot>  each iteration plans one of 32 seeded layouts in turn: blocks
//                                   and mats the robot can step onto (up to 0.8 x its step-height
//                                   limit), walls it must go around (0.5 m high), rotated, in a
//                                   corridor 1.2 m wide along the route. Counters: p50_ms / p99_ms
//                                   over the iterations, unreachable (layouts the search refused),
//                                   searched (layouts the primitives could not do alone),
//                                   footsteps (mean).
// Run: walk-bench --benchmark_filter=FootstepPlan5m --benchmark_repetitions=5
//        --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "walk/gait/gait_limits.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/scenario/route_planner.hpp"

#include "bench_gait_limits.hpp"
#include "bench_random_layout.hpp"

namespace {

using walk::scenario::RoutePlanner;
using walk::scenario::RouteRequest;
using walk::scenario::Waypoint;

using walk::bench::limitsOf;

using walk::bench::randomLayout;

void BM_FootstepPlan5mRandom20(benchmark::State& state, const std::string& robot) {
  const walk::gait::GaitLimits& L = limitsOf(robot);
  const double scale = robot == "small" ? L.leg_length_m / 0.72 : 1.0;  // the corridor for the leg length
  const RoutePlanner planner(L);
  const double sep = planner.resolveLimits({}).foot_separation_m;
  std::vector<walk::terrain::Terrain> layouts;
  for (unsigned s = 0; s < 32; ++s) layouts.push_back(randomLayout(1000 + s, L, scale));
  const std::vector<Waypoint> wps = {{5.0 * scale, 0.0, 0.0}};
  RouteRequest req;
  req.feet = {walk::gait::FootPlacement{0.0, sep / 2, 0.0, 0.0}, walk::gait::FootPlacement{0.0, -sep / 2, 0.0, 0.0}};
  req.waypoints = wps;
  std::vector<walk::gait::FootstepPlanStep> steps;
  steps.reserve(4096);
  // Which layouts the motion primitives alone cannot do.
  walk::scenario::RoutePlannerOptions no_search = planner.options();
  no_search.search = false;
  const RoutePlanner primitives_only(L, no_search);
  int searched = 0;
  for (const auto& t : layouts) {
    try {
      primitives_only.plan(req, t, steps);
    } catch (const walk::scenario::RouteError&) {
      ++searched;
    }
  }
  std::vector<double> ms;
  int unreachable = 0;
  double footsteps = 0;
  std::size_t i = 0;
  for (auto _ : state) {
    const auto& t = layouts[i++ % layouts.size()];
    const auto t0 = std::chrono::steady_clock::now();
    try {
      planner.plan(req, t, steps);
      footsteps += static_cast<double>(steps.size());
    } catch (const walk::scenario::RouteError&) {
      ++unreachable;
    }
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    benchmark::DoNotOptimize(steps.data());
  }
  std::sort(ms.begin(), ms.end());
  auto pct = [&](double p) { return ms.empty() ? 0.0 : ms[std::min(ms.size() - 1, static_cast<std::size_t>(p * ms.size()))]; };
  state.counters["p50_ms"] = pct(0.5);
  state.counters["p99_ms"] = pct(0.99);
  state.counters["max_ms"] = ms.empty() ? 0.0 : ms.back();
  state.counters["unreachable"] = unreachable;
  state.counters["searched"] = searched;
  state.counters["footsteps"] = ms.empty() ? 0.0 : footsteps / std::max<double>(1.0, double(ms.size() - unreachable));
}
BENCHMARK_CAPTURE(BM_FootstepPlan5mRandom20, adult, std::string("adult"))->Unit(benchmark::kMillisecond)->Iterations(64);
BENCHMARK_CAPTURE(BM_FootstepPlan5mRandom20, small, std::string("small"))->Unit(benchmark::kMillisecond)->Iterations(64);

}  // namespace
