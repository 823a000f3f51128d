// Nice ticks (1, 2, 5 x 10^k) and tick-label formatting.
#include "walk/plot/ticks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace walk::plot {
namespace {

Ticks ticksWithStep(double lo, double hi, double step) {
  Ticks t;
  t.step = step;
  const double eps = step * 1e-9;
  const double first = std::ceil((lo - eps) / step);
  const double last = std::floor((hi + eps) / step);
  for (double k = first; k <= last && t.values.size() < 1000; k += 1.0) {
    double v = k * step;
    if (std::abs(v) < step * 1e-9) v = 0.0;
    t.values.push_back(v);
  }
  return t;
}

std::string printfDouble(const char* fmt, int digits, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, digits, v);
  return buf;
}

// The next smaller {1, 2, 5} x 10^k step.
double finerStep(double step) {
  const double mag = std::pow(10.0, std::floor(std::log10(step) + 1e-9));
  const double norm = step / mag;
  if (norm > 4.0) return 2.0 * mag;
  if (norm > 1.5) return mag;
  return 0.5 * mag;
}

}  // namespace

double niceStep(double raw_step) {
  const double mag = std::pow(10.0, std::floor(std::log10(raw_step)));
  const double norm = raw_step / mag;
  for (double m : {1.0, 2.0, 5.0})
    if (norm <= m * (1.0 + 1e-9)) return m * mag;
  return 10.0 * mag;
}

Ticks niceTicks(double lo, double hi, int target_count) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi) || !std::isfinite(hi - lo))
    return {};
  // Nearest nice step in the log sense (Heckbert's rounding: 1.5 -> 2, 3 -> 5, 7 -> 10),
  // then finer while fewer than three ticks fall inside the interval.
  const double raw = (hi - lo) / std::max(1, target_count);
  const double mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double norm = raw / mag;
  const double m = norm < 1.5 ? 1.0 : norm < 3.0 ? 2.0 : norm < 7.0 ? 5.0 : 10.0;
  Ticks t = ticksWithStep(lo, hi, m * mag);
  for (int i = 0; i < 6 && t.values.size() < 3; ++i) t = ticksWithStep(lo, hi, finerStep(t.step));
  return t;
}

Ticks coarserTicks(double lo, double hi, double step) {
  if (!std::isfinite(step) || !(step > 0.0)) return {};
  return ticksWithStep(lo, hi, niceStep(step * 1.5));
}

std::vector<std::string> formatTicks(const std::vector<double>& values, double step) {
  if (!std::isfinite(step) || !(step > 0.0)) return std::vector<std::string>(values.size(), "?");
  double max_abs = 0.0;
  for (double v : values) max_abs = std::max(max_abs, std::abs(v));
  const int step_exp = static_cast<int>(std::floor(std::log10(step) + 1e-9));
  const bool scientific = max_abs >= 1e6 || step < 1e-4;
  const int common_exp =
      max_abs > 0.0 ? static_cast<int>(std::floor(std::log10(max_abs) + 1e-9)) : step_exp;
  std::vector<std::string> labels;
  labels.reserve(values.size());
  for (double v : values) {
    if (!scientific) {
      labels.push_back(printfDouble("%.*f", std::max(0, -step_exp), v == 0.0 ? 0.0 : v));
      continue;
    }
    if (v == 0.0) {
      labels.emplace_back("0");
      continue;
    }
    // Mantissa with the digits the step needs, one exponent for all labels: 0.5e6, 1.0e6.
    const std::string mantissa =
        printfDouble("%.*f", std::max(0, common_exp - step_exp), v / std::pow(10.0, common_exp));
    labels.push_back(mantissa + "e" + std::to_string(common_exp));
  }
  return labels;
}

}  // namespace walk::plot
