// The whole COG-height optimisation of Table 5-1's walk on the adult robot (issue budget 1.2 s),
// and one evaluation + gradient of the pipeline.
#include <benchmark/benchmark.h>

#include <string>

#include "robots.hpp"
#include "walk/cog_opt/cz_optimizer.hpp"
#include "walk/gait/footstep_plan.hpp"

namespace {

const walk::gait::FootstepPlan& plan51() {
  static const walk::gait::FootstepPlan p =
      walk::gait::loadFootstepPlan(std::string(WALK_SOURCE_DIR) + "/scenarios/plans/adult_table_5_1.yaml");
  return p;
}

void BM_CzOptimizeTable51(benchmark::State& state) {
  walk::cog_opt::CzPipeline pipe(walk::test::adultRobot(), plan51());
  for (auto _ : state) {
    auto r = walk::cog_opt::optimizeCz(pipe, 0.75);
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

}  // namespace
