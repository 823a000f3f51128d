// Foothold fit: the sole rectangle on one support surface (foothold.hpp).
#include "walk/scenario/foothold.hpp"

#include <array>
#include <cmath>

namespace walk::scenario {

const char* footSampleName(int sample) {
  static constexpr std::array<const char*, 9> names = {"rear-right corner", "front-right corner", "front-left corner",
                                                        "rear-left corner",  "right edge",        "front edge",
                                                        "left edge",         "rear edge",         "centre"};
  static constexpr std::array<const char*, 8> margin_names = {
      "rear-right corner + edge margin", "front-right corner + edge margin", "front-left corner + edge margin",
      "rear-left corner + edge margin",  "right edge + edge margin",         "front edge + edge margin",
      "left edge + edge margin",         "rear edge + edge margin"};
  if (sample >= 9 && sample < 17) return margin_names[static_cast<std::size_t>(sample - 9)];
  return sample >= 0 && sample < 9 ? names[static_cast<std::size_t>(sample)] : "?";
}

FootholdFit fitFoothold(const terrain::Terrain& terrain, const gait::GaitLimits& limits, Side side, double x_m,
                        double y_m, double yaw_rad, double tolerance_m, double edge_margin_m,
                        double toe_overhang_m, double overhang_min_drop_m) {
  FootholdFit fit;
  const terrain::Terrain::Support centre = terrain.supportUnder(x_m, y_m);
  fit.z_m = centre.z_m;
  fit.object = centre.object;
  fit.normal_W = centre.normal_W;
  const Eigen::Vector2d lo = limits.footMin(side), hi = limits.footMax(side);
  const Eigen::Vector2d mid = 0.5 * (lo + hi);
  const std::array<Eigen::Vector2d, 9> local = {
      Eigen::Vector2d(lo.x(), lo.y()), Eigen::Vector2d(hi.x(), lo.y()), Eigen::Vector2d(hi.x(), hi.y()),
      Eigen::Vector2d(lo.x(), hi.y()), Eigen::Vector2d(mid.x(), lo.y()), Eigen::Vector2d(hi.x(), mid.y()),
      Eigen::Vector2d(mid.x(), hi.y()), Eigen::Vector2d(lo.x(), mid.y()), mid};
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  // Plane of the support at the sole frame: z = z0 + g . (p - p0), g the slope from the normal.
  const Eigen::Vector3d& n = centre.normal_W;
  const Eigen::Vector2d grad(-n.x() / n.z(), -n.y() / n.z());
  // Samples 9..16: the 8 outer samples of the rectangle grown by the edge margin.
  const int n_samples = edge_margin_m > 0.0 ? 17 : 9;
  for (int k = 0; k < n_samples; ++k) {
    Eigen::Vector2d q = k < 9 ? local[k] : local[k - 9];
    if (k >= 9) {
      // Grow away from the centre along each axis where the sample lies on the rectangle's boundary.
      for (int a = 0; a < 2; ++a) {
        if (q[a] == lo[a]) q[a] -= edge_margin_m;
        else if (q[a] == hi[a]) q[a] += edge_margin_m;
      }
    }
    auto mismatchAt = [&](const Eigen::Vector2d& q_S, int& object) {
      const Eigen::Vector2d d(c * q_S.x() - s * q_S.y(), s * q_S.x() + c * q_S.y());
      const terrain::Terrain::Support sup = terrain.supportUnder(x_m + d.x(), y_m + d.y());
      object = sup.object;
      return sup.z_m - (centre.z_m + grad.dot(d));
    };
    int object = -1;
    double mismatch = mismatchAt(q, object);
    // A toe over a drop: the sole toe_overhang_m behind the sample bears on the plane instead.
    const bool front = local[k < 9 ? k : k - 9].x() == hi.x();
    if (front && toe_overhang_m > 0.0 && mismatch < -std::max(tolerance_m, overhang_min_drop_m)) {
      int back_object = -1;
      const double back = mismatchAt(Eigen::Vector2d(hi.x() - toe_overhang_m, q.y()), back_object);
      if (std::abs(back) <= tolerance_m) continue;
    }
    if (std::abs(mismatch) > tolerance_m) {
      fit.bad_sample = k;
      fit.bad_object = object;
      fit.height_mismatch_m = mismatch;
      return fit;
    }
  }
  fit.ok = true;
  return fit;
}

}  // namespace walk::scenario
