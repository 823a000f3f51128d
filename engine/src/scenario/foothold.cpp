// Foothold fit: the sole rectangle on one support surface (foothold.hpp).
#include "walk/scenario/foothold.hpp"

#include <array>
#include <cmath>

namespace walk::scenario {

const char* footSampleName(int sample) {
  static constexpr std::array<const char*, 9> names = {"rear-right corner", "front-right corner", "front-left corner",
                                                        "rear-left corner",  "right edge",        "front edge",
                                                        "left edge",         "rear edge",         "centre"};
  return sample >= 0 && sample < 9 ? names[static_cast<std::size_t>(sample)] : "?";
}

FootholdFit fitFoothold(const terrain::Terrain& terrain, const gait::GaitLimits& limits, Side side, double x_m,
                        double y_m, double yaw_rad, double tolerance_m) {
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
  for (int k = 0; k < 9; ++k) {
    const Eigen::Vector2d d(c * local[k].x() - s * local[k].y(), s * local[k].x() + c * local[k].y());
    const double px = x_m + d.x(), py = y_m + d.y();
    const terrain::Terrain::Support sup = terrain.supportUnder(px, py);
    const double plane_z = centre.z_m + grad.dot(d);
    const double mismatch = sup.z_m - plane_z;
    if (std::abs(mismatch) > tolerance_m) {
      fit.bad_sample = k;
      fit.bad_object = sup.object;
      fit.height_mismatch_m = mismatch;
      return fit;
    }
  }
  fit.ok = true;
  return fit;
}

}  // namespace walk::scenario
