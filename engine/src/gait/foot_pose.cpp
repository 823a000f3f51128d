// Foot poses following the terrain surface.
#include "walk/gait/foot_pose.hpp"

#include <algorithm>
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

double largestStepHeightChange_m(const Footholds& footholds) {
  double largest = 0.0;
  for (std::size_t i = 1; i < footholds.size(); ++i)
    for (int side = 0; side < 2; ++side) {
      const double z = footholds[i][static_cast<std::size_t>(side)].p.z();
      const double z_before = footholds[i - 1][static_cast<std::size_t>(side)].p.z();
      if (std::abs(z - z_before) < 1e-12 && footholds[i][static_cast<std::size_t>(side)].p == footholds[i - 1][static_cast<std::size_t>(side)].p)
        continue;  // this foot did not move at step i
      const double z_other = footholds[i][static_cast<std::size_t>(1 - side)].p.z();
      largest = std::max({largest, std::abs(z - z_before), std::abs(z - z_other)});
    }
  return largest;
}

double headingOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace walk::gait
