// Foot poses following the terrain surface.
#include "walk/gait/foot_pose.hpp"

#include <cmath>

namespace walk::gait {

Eigen::Matrix3d surfaceAlignedRotation(const Eigen::Vector3d& n, double yaw_rad) {
  const Eigen::Vector3d d(std::cos(yaw_rad), std::sin(yaw_rad), 0.0);
  const Eigen::Vector3d x = (d - d.dot(n) * n).normalized();
  Eigen::Matrix3d R;
  R.col(0) = x;
  R.col(1) = n.cross(x);
  R.col(2) = n;
  return R;
}

Pose footPose(const FootPlacement& p, const terrain::Terrain& terrain) {
  constexpr double kSupportTolerance_m = 0.005;
  Pose X;
  X.p = Eigen::Vector3d(p.x_m, p.y_m, p.z_m);
  X.R = surfaceAlignedRotation(terrain.surfaceNormal(p.x_m, p.y_m, p.z_m + kSupportTolerance_m), p.yaw_rad);
  return X;
}

Footholds resolveFootholds(const FootstepPlan& plan, const std::array<FootPlacement, 2>& initial_feet) {
  Footholds out;
  out.reserve(plan.steps.size() + 1);
  out.push_back({footPose(initial_feet[0], plan.terrain), footPose(initial_feet[1], plan.terrain)});
  for (const FootstepPlanStep& s : plan.steps) {
    std::array<Pose, 2> next = out.back();
    next[static_cast<std::size_t>(index(s.side))] = footPose(s.placement, plan.terrain);
    out.push_back(next);
  }
  return out;
}

double headingOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace walk::gait
