// The whole COG-height optimisation of Table 5-1's walk on the adult robot (issue budget 1.2 s),
// one evaluation + gradient of the pipeline, and the real-time database lookup (budget 50 us).
#include <benchmark/benchmark.h>

#include <string>

#include "robots.hpp"
#include "walk/cog_opt/cz_database.hpp"
#include "walk/cog_opt/cz_optimizer.hpp"
#include "walk/gait/footstep_plan.hpp"

namespace {

const walk::gait::FootstepPlan& plan51() {
  static const walk::gait::FootstepPlan p =
      walk::gait::loadFootstepPlan(std::string(WALK_SOURCE_DIR) + "/scenarios/plans/adult_table_5_1.yaml");
  return p;
}

// From the best constant c_z (0.7481 m, walk-plan optimize-cz --best-constant; the knee-margin
// reach bound is not active there, docs/COG_HEIGHT_OPT.md).
void BM_CzOptimizeTable51(benchmark::State& state) {
  walk::cog_opt::CzPipeline pipe(walk::test::adultRobot(), plan51());
  for (auto _ : state) {
    auto r = walk::cog_opt::optimizeCz(pipe, 0.7481);
    benchmark::DoNotOptimize(r.cost_per_iteration.back());
  }
}
BENCHMARK(BM_CzOptimizeTable51)->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_CzEvaluateAndGradient(benchmark::State& state) {
  walk::cog_opt::CzPipeline pipe(walk::test::adultRobot(), plan51());
  std::vector<double> cz(static_cast<std::size_t>(pipe.samples()), 0.72), g(cz.size());
  for (auto _ : state) {
    pipe.evaluate(cz);
    pipe.gradient(g);
    benchmark::DoNotOptimize(g.data());
  }
}
BENCHMARK(BM_CzEvaluateAndGradient)->Unit(benchmark::kMillisecond);

// One lookup with interpolation on the stored adult table (a query inside a cell: 8 corners).
void BM_CzDatabaseLookup(benchmark::State& state) {
  static const walk::cog_opt::CzDatabase db =
      walk::cog_opt::loadCzDatabase(std::string(WALK_SOURCE_DIR) + "/scenarios/cz_database/cz_database.json");
  const walk::cog_opt::CzLookup lookup(db.robot("adult"));
  std::vector<double> cz(static_cast<std::size_t>(lookup.knots()));
  walk::cog_opt::CzQuery q{0.083, 0.031, 1.87};
  for (auto _ : state) {
    lookup.lookup(q, cz);
    benchmark::DoNotOptimize(cz.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CzDatabaseLookup)->Unit(benchmark::kNanosecond);

}  // namespace
