// Chart rendering (cairo) + PNG encoding cost for the typical sizes the tools write.
//   walk-bench --benchmark_filter=Png --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>

#include "walk/plot/png_plot.hpp"

namespace wp = walk::plot;

namespace {

wp::Chart denseChart(int series, int points) {
  wp::Chart chart{"Dense chart", "t [s]", "q [rad]", {}};
  for (int s = 0; s < series; ++s) {
    wp::Series ser{"series " + std::to_string(s), {}, {}};
    for (int i = 0; i < points; ++i) {
      const double t = i * 0.002;
      ser.x.push_back(t);
      ser.y.push_back(0.4 * std::sin(5.0 * t + s) + 0.02 * std::sin(37.0 * t * (s + 1)));
    }
    chart.series.push_back(std::move(ser));
  }
  return chart;
}

std::string benchPath() {
  return (std::filesystem::temp_directory_path() / "walk_plot_bench.png").string();
}

// 1000 x 600, 5 series x 5000 points: layout, drawing, PNG encoding and the file write.
void BM_WritePng_1000x600_5x5000(benchmark::State& state) {
  const wp::Chart chart = denseChart(5, 5000);
  const std::string path = benchPath();
  for (auto _ : state) wp::writePng(path, chart, 1000, 600);
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
  std::filesystem::remove(path);
}
BENCHMARK(BM_WritePng_1000x600_5x5000)->Unit(benchmark::kMillisecond);

// Random data: every segment spans much of the plot (worst case for the rasteriser).
void BM_WritePng_1000x600_noise_2x5000(benchmark::State& state) {
  wp::Chart chart{"Noise", "", "", {}};
  std::uint32_t seed = 12345;
  for (int s = 0; s < 2; ++s) {
    wp::Series ser{"noise", {}, {}};
    for (int i = 0; i < 5000; ++i) {
      seed = seed * 1664525u + 1013904223u;
      ser.x.push_back(i);
      ser.y.push_back(static_cast<double>(seed >> 8) / (1u << 24));
    }
    chart.series.push_back(std::move(ser));
  }
  const std::string path = benchPath();
  for (auto _ : state) wp::writePng(path, chart, 1000, 600);
  std::filesystem::remove(path);
}
BENCHMARK(BM_WritePng_1000x600_noise_2x5000)->Unit(benchmark::kMillisecond);

}  // namespace
