// Closed-loop walking (issue 5): a whole 10-step flat walk of each robot in the Bullet world with
// the WalkingController (LQSI re-plan + stabiliser + whole-body IK + feed-forward per 5 ms cycle,
// 5 physics steps of 1 ms per cycle). The world, the gait, the planned feed-forward and the
// controller are built outside the timed part; the counter rt_factor = simulated seconds per
// second of CPU time (the machine is shared: wall time is inflated by the load) (issue 5: >= 10 small, >= 3 adult). ControllerUpdate times update() alone,
// ControllerStart start() alone.
#include <benchmark/benchmark.h>

#include <memory>

#include "../control/control_test_helpers.hpp"

namespace {

using walk::control::test::WalkRig;
using walk::control::test::WalkSetup;

WalkSetup setupFor(const char* robot) {
  WalkSetup s;
  s.plan_file = walk::control::test::planPath(std::string(robot) + "_flat_10.yaml");
  s.sim_model = std::string(robot) == "small" ? &walk::test::smallRobot() : &walk::test::adultRobot();
  s.settle_after_s = 0.0;
  return s;
}

void BM_ClosedLoopWalk(benchmark::State& state, const char* robot) {
  const WalkSetup setup = setupFor(robot);
  double sim_s = 0.0;
  bool ok = true;
  for (auto _ : state) {
    state.PauseTiming();
    auto rig = std::make_unique<WalkRig>(setup);
    state.ResumeTiming();
    const walk::control::test::WalkResult r = rig->run();
    state.PauseTiming();
    sim_s = r.t_end_s;
    ok = ok && r.finished && !r.fell;
    rig.reset();
    state.ResumeTiming();
  }
  if (!ok) state.SkipWithError("the walk did not complete");
  state.counters["sim_s"] = sim_s;
  state.counters["rt_factor"] = benchmark::Counter(sim_s, benchmark::Counter::kIsIterationInvariantRate);
}
BENCHMARK_CAPTURE(BM_ClosedLoopWalk, small_flat_10, "small")->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_CAPTURE(BM_ClosedLoopWalk, adult_flat_10, "adult")->Unit(benchmark::kMillisecond)->Iterations(1);

void BM_ControllerUpdate(benchmark::State& state, const char* robot) {
  const WalkSetup setup = setupFor(robot);
  std::unique_ptr<WalkRig> rig;
  auto fresh = [&] {
    rig = std::make_unique<WalkRig>(setup);
    for (int i = 0; i < 40; ++i) rig->cycle();
  };
  fresh();
  for (auto _ : state) {
    rig->controller.update(rig->state, rig->sensors->readings(), rig->command);
    state.PauseTiming();
    rig->motors.write(rig->command);
    rig->runner->runCycle();
    rig->motors.read(rig->state);
    if (!rig->controller.running()) fresh();
    state.ResumeTiming();
  }
}
BENCHMARK_CAPTURE(BM_ControllerUpdate, small, "small")->Unit(benchmark::kMicrosecond)->Iterations(1000);
BENCHMARK_CAPTURE(BM_ControllerUpdate, adult, "adult")->Unit(benchmark::kMicrosecond)->Iterations(1000);

// WalkingController::start() on the flat walk's gait from its first posture (what a re-plan pays
// once the gait is ready: per-gait arrays, the first 3 samples of the planned motion).
void BM_ControllerStart(benchmark::State& state, const char* robot) {
  const WalkSetup setup = setupFor(robot);
  WalkRig rig(setup);
  for (auto _ : state) {
    rig.controller.start(rig.gait, rig.q0);
    benchmark::DoNotOptimize(rig.controller.running());
  }
  state.counters["samples"] = static_cast<double>(rig.gait.samples.size());
}
BENCHMARK_CAPTURE(BM_ControllerStart, small, "small")->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(BM_ControllerStart, adult, "adult")->Unit(benchmark::kMicrosecond);

}  // namespace
