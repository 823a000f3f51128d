// Gait generation (excluding the IK): the 10-step flat plan of the small robot
// (scenarios/plans/small_flat_10.yaml, 7.0 s of walk at 5 ms = 1401 samples, LQSI planned over
// the walk plus 1.9 s of padding). Model loading and limits derivation are outside the loop.
#include <benchmark/benchmark.h>

#include <string>

#include "walk/gait/gait_generator.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/terrain/terrain.hpp"

namespace {

std::string planPath(const char* name) { return std::string(WALK_DATA_DIR) + "/scenarios/plans/" + name; }

const walk::gait::GaitLimits& smallLimits() {
  static const walk::gait::GaitLimits limits =
      walk::gait::gaitLimitsFromModel(walk::loadUrdf(walk::robotUrdfPath("small")));
  return limits;
}

// The whole pipeline: validation, schedule, ZMP reference, COG height, LQSI, swing feet, samples.
void BM_GaitGenerateSmallFlat10(benchmark::State& state) {
  const walk::gait::FootstepPlan plan = walk::gait::loadFootstepPlan(planPath("small_flat_10.yaml"));
  const walk::gait::GaitGenerator generator(smallLimits());
  std::size_t samples = 0;
  for (auto _ : state) {
    const walk::gait::GaitTrajectory g = generator.generate(plan);
    samples = g.samples.size();
    benchmark::DoNotOptimize(g.samples.back().p_WCog);
  }
  state.counters["samples"] = static_cast<double>(samples);
}
BENCHMARK(BM_GaitGenerateSmallFlat10)->Unit(benchmark::kMillisecond);

// Parsing the YAML plan and validating it against the robot.
void BM_GaitParseAndValidateSmallFlat10(benchmark::State& state) {
  const std::string path = planPath("small_flat_10.yaml");
  for (auto _ : state) {
    const walk::gait::FootstepPlan plan = walk::gait::loadFootstepPlan(path);
    walk::gait::validatePlan(plan, smallLimits());
    benchmark::DoNotOptimize(plan.steps.data());
  }
}
BENCHMARK(BM_GaitParseAndValidateSmallFlat10)->Unit(benchmark::kMicrosecond);

// One support-height query on a terrain of 20 objects.
void BM_TerrainGroundHeight20Objects(benchmark::State& state) {
  walk::terrain::Terrain t;
  for (int i = 0; i < 20; ++i) {
    t.add(walk::terrain::TerrainObject::box("b" + std::to_string(i), {0.1 * i, 0.0, 0.01 * (i + 1)},
                                            {0.1, 0.4, 0.02 * (i + 1)}, 0.1 * i));
  }
  double x = 0.0;
  for (auto _ : state) {
    x = x > 2.0 ? 0.0 : x + 0.013;
    benchmark::DoNotOptimize(t.groundHeight(x, 0.05));
  }
}
BENCHMARK(BM_TerrainGroundHeight20Objects);

}  // namespace
