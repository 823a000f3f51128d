// "Nice" axis ticks: steps of 1, 2 or 5 x 10^k, and their labels.
#pragma once

#include <string>
#include <vector>

namespace walk::plot {

// Smallest step of the form {1, 2, 5} x 10^k that is >= raw_step (> 0, finite).
double niceStep(double raw_step);

// Tick values: every multiple of a nice step inside [lo, hi] (lo < hi). The step is the nice
// value nearest to (hi - lo) / target_count, made finer until at least three ticks fit.
// Non-finite or empty intervals give no ticks.
struct Ticks {
  double step = 0.0;
  std::vector<double> values;
};
Ticks niceTicks(double lo, double hi, int target_count);

// Ticks with the next coarser nice step than `step` (1 -> 2 -> 5 -> 10 ...), same interval.
Ticks coarserTicks(double lo, double hi, double step);

// Labels for ticks spaced `step` apart: fixed notation with just enough decimals for the step
// (a 0.2 step gives "0.2", "0.4"); scientific with one exponent for all labels ("0.5e6",
// "1.0e6", "1.5e6") when magnitudes reach 1e6 or the step is below 1e-4. Zero is never "-0"
// ("0.0" in fixed notation with one decimal, "0" in scientific notation).
std::vector<std::string> formatTicks(const std::vector<double>& values, double step);

}  // namespace walk::plot
