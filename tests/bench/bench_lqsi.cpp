// LQSI re-plan and preview-servo step (Table 4-2 of the dissertation: 0.86 ms re-plan plus
// 0.68 ms set-up for a 1.9 s horizon at 5 ms; preview 0.038 ms).
//
//   LqsiReplan/<samples>: one receding-horizon re-plan over <samples> inputs: w_k^2 from the
//     heights, ZOH matrices (4-12) of every sample, S_inf (doubling DARE at the final height),
//     the backward recursion (gains) and both axes' v and forward passes, then advance one step.
//     Two different height profiles alternate so nothing carries over between iterations.
//   PreviewStep: one control step of the cart-table preview servo for both axes (1.6 s preview).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "walk/lqsi/lqsi_controller.hpp"
#include "walk/lqsi/preview_control.hpp"
#include "walk/lqsi/straight_walk_reference.hpp"

namespace {

using namespace walk::lqsi;

struct Inputs {
  std::vector<double> rx, ry, cz[2], pz;
};

Inputs makeInputs(std::size_t len, double dt) {
  const ZmpReference zmp = straightWalkZmp(StraightWalk{});
  Inputs in;
  for (std::size_t k = 0; k < len; ++k) {
    const double t = static_cast<double>(k) * dt;
    const Eigen::Vector3d p = zmp.position(std::fmod(t, zmp.duration()));
    in.rx.push_back(p.x());
    in.ry.push_back(p.y());
    in.pz.push_back(0.0);
    in.cz[0].push_back(0.2 + 0.03 * std::sin(14.0 * t));
    in.cz[1].push_back(0.21 + 0.02 * std::sin(9.0 * t + 0.5));
  }
  return in;
}

void LqsiReplan(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const Inputs in = makeInputs(static_cast<std::size_t>(n) + 1, 0.005);
  LqsiController c(LqsiParams{}, n);
  Eigen::Vector3d x(in.rx[0], 0.0, in.rx[0]), y(in.ry[0], 0.0, in.ry[0]);
  int flip = 0;
  for (auto _ : state) {
    const ReferenceWindow w{in.rx, in.ry, in.cz[flip], in.pz};
    const auto next = c.replanAndAdvance(x, y, w);
    benchmark::DoNotOptimize(next);
    flip ^= 1;
  }
  state.counters["s_per_sample"] = benchmark::Counter(
      static_cast<double>(state.iterations()) * n,
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.SetComplexityN(n);
}
BENCHMARK(LqsiReplan)->Arg(100)->Arg(380)->Arg(1000)->Arg(4000)->Unit(benchmark::kMicrosecond);

void PreviewStep(benchmark::State& state) {
  PreviewController pc(PreviewParams{});
  const int nl = pc.previewSamples();
  const Inputs in = makeInputs(4000, 0.005);
  PreviewAxisState sx, sy;
  std::size_t k = 0;
  for (auto _ : state) {
    pc.step(sx, std::span<const double>(in.rx).subspan(k, static_cast<std::size_t>(nl) + 1));
    pc.step(sy, std::span<const double>(in.ry).subspan(k, static_cast<std::size_t>(nl) + 1));
    benchmark::DoNotOptimize(sx);
    benchmark::DoNotOptimize(sy);
    k = (k + 1) % (4000 - static_cast<std::size_t>(nl) - 1);
  }
}
BENCHMARK(PreviewStep)->Unit(benchmark::kNanosecond);

}  // namespace
