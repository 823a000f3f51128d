// Joint-limit cost H^2 (5-2).
#include "walk/cog_opt/cost_weights.hpp"

#include <limits>

namespace walk::cog_opt {

double jointLimitCost(double th, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return 0.0;  // unbounded (continuous) joint
  if (!(th > lo && th < hi)) return std::numeric_limits<double>::infinity();
  const double u = (hi - th) * (th - lo);
  return 1.0 / (u * u);
}

double jointLimitCostDerivative(double th, double lo, double hi) {
  if (!std::isfinite(lo) || !std::isfinite(hi)) return 0.0;
  if (!(th > lo && th < hi)) return std::numeric_limits<double>::quiet_NaN();
  const double u = (hi - th) * (th - lo);
  return -2.0 / (u * u * u) * (hi + lo - 2.0 * th);
}

}  // namespace walk::cog_opt
