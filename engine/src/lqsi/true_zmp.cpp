// True-pendulum ZMP of a sampled COG path (4-1) by central differences.
#include "walk/lqsi/true_zmp.hpp"

#include <stdexcept>

namespace walk::lqsi {

namespace {

std::vector<double> secondDifference(std::span<const double> v, double dt_s) {
  const std::size_t n = v.size();
  std::vector<double> d(n);
  const double inv = 1.0 / (dt_s * dt_s);
  for (std::size_t k = 1; k + 1 < n; ++k) d[k] = (v[k + 1] - 2.0 * v[k] + v[k - 1]) * inv;
  d[0] = d[1];
  d[n - 1] = d[n - 2];
  return d;
}

}  // namespace

std::vector<double> trueZmp(std::span<const double> c, std::span<const double> cz,
                            std::span<const double> pz, double dt_s, double g) {
  const std::size_t n = c.size();
  if (n < 3 || cz.size() != n || pz.size() != n) {
    throw std::invalid_argument("trueZmp: need >= 3 samples of COG, c_z and p_z of equal length");
  }
  const std::vector<double> cdd = secondDifference(c, dt_s);
  const std::vector<double> czdd = secondDifference(cz, dt_s);
  std::vector<double> p(n);
  for (std::size_t k = 0; k < n; ++k) p[k] = c[k] - cdd[k] * (cz[k] - pz[k]) / (g + czdd[k]);
  return p;
}

}  // namespace walk::lqsi
