// Gait generation (excluding the IK): the 10-step flat plan of the small robot
// (scenarios/plans/small_flat_10.yaml, 7.0 s of walk at 5 ms = 1401 samples, LQSI planned over
// the walk plus 1.9 s of padding). Model loading and limits derivation are outside the loop.
#include <benchmark/benchmark.h>

#include <string>

#include "walk/gait/gait_generator.hpp"
#include "walk/model/data_dir.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/gait/zmp_dynamics_filter.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/terrain/terrain.hpp"

namespace {

std::string planPath(const char* name) { return walk::dataDir() + "/scenarios/plans/" + name; }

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

// Gait + IK at every sample + the multibody ZMP filter (zmp_dynamics_filter.hpp), the settings
// of tests/walk's EveryWalk: the small robot with its hand tasks. small_flat_10: the true ZMP is
// inside at pass 0, so the filter costs one walkDynamics (Newton-Euler per sample) and stops;
// small_slope_10deg (heel lift, slope-following swing as test::terrainGaitOptions): two
// corrective passes (LQSI + IK + Newton-Euler each). Counters: passes, min_margin_mm and
// real_time_ratio = walk duration / planning time.
void BM_WalkPlanZmpFiltered(benchmark::State& state, const char* plan_file, bool terrain_gait) {
  const walk::Model model = walk::loadUrdf(walk::robotUrdfPath("small"));
  const walk::gait::FootstepPlan plan = walk::gait::loadFootstepPlan(planPath(plan_file));
  const walk::gait::GaitLimits limits = walk::gait::gaitLimitsFromModel(model);
  walk::gait::GaitOptions gait_options;
  if (terrain_gait) {
    gait_options.heel_lift.enabled = true;
    gait_options.swing.follow_slope = true;
  }
  const walk::gait::GaitGenerator generator(limits, gait_options);
  walk::gait::WalkPlannerOptions options;
  options.limb_frames = {"l_hand", "r_hand"};
  const walk::gait::WalkPlanner planner(model, options);
  const walk::gait::ZmpDynamicsFilter filter(model, limits, generator, planner);
  double duration_s = 0.0, margin_m = 0.0;
  std::size_t passes = 0;
  for (auto _ : state) {
    const walk::gait::ZmpDynamicsFilterResult r = filter.run(generator.generate(plan));
    if (!r.plan.success) state.SkipWithError(r.plan.message.c_str());
    duration_s = r.gait.duration();
    passes = r.passes.size();
    margin_m = r.best().min_margin_m;
    benchmark::DoNotOptimize(r.plan.q.back().data());
  }
  state.counters["passes"] = static_cast<double>(passes);
  state.counters["min_margin_mm"] = margin_m * 1e3;
  state.counters["real_time_ratio"] = benchmark::Counter(duration_s, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_WalkPlanZmpFiltered, small_flat_10, "small_flat_10.yaml", false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_WalkPlanZmpFiltered, small_slope_10deg, "small_slope_10deg.yaml", true)->Unit(benchmark::kMillisecond);

}  // namespace
