// Hip position and the reach-limited COG height of a supporting leg.
#include "walk/gait/leg_reach.hpp"

#include <cmath>
#include <limits>

namespace walk::gait {

Eigen::Vector3d hipPosition(const GaitLimits& L, Side leg, const Eigen::Vector3d& p_WCog, double yaw_rad) {
  const Eigen::Vector3d& off = leg == Side::Left ? L.p_CogLeftHip : L.p_CogRightHip;
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  return p_WCog + Eigen::Vector3d(c * off.x() - s * off.y(), s * off.x() + c * off.y(), off.z());
}

double hipToSoleDistance(const GaitLimits& L, Side leg, const Eigen::Vector3d& p_WSole, const Eigen::Vector3d& p_WCog,
                         double yaw_rad) {
  return (hipPosition(L, leg, p_WCog, yaw_rad) - p_WSole).norm();
}

double maxCogHeightForReach(const GaitLimits& L, Side leg, const Eigen::Vector3d& p_WSole,
                            const Eigen::Vector2d& p_WCog_xy, double yaw_rad) {
  if (!(L.max_hip_to_sole_m > 0.0)) return std::numeric_limits<double>::infinity();
  const Eigen::Vector3d hip0 = hipPosition(L, leg, Eigen::Vector3d(p_WCog_xy.x(), p_WCog_xy.y(), 0.0), yaw_rad);
  const double horizontal2 = (hip0.head<2>() - p_WSole.head<2>()).squaredNorm();
  const double r2 = L.max_hip_to_sole_m * L.max_hip_to_sole_m;
  if (horizontal2 > r2) return -std::numeric_limits<double>::infinity();
  // hip_z = c_z + off_z <= sole_z + sqrt(r^2 - horizontal^2)
  return p_WSole.z() + std::sqrt(r2 - horizontal2) - hip0.z();
}

}  // namespace walk::gait
