#pragma once
// The sagittal-plane leg of both robots for the stair geometry tests (docs/FOOTSTEP_PLAN.md,
// "Small stairs: geometry", "Adult stairs: geometry"): thigh = shank, the ankle pitch axis a fixed
// height above the sole, the pelvis upright. Both URDFs share the pitch ranges used by legMargin:
// knee [0, 2.3], ankle pitch [-1, 1], hip pitch [-1.6, 0.6] rad.
#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/Core>

#include "walk/model/model.hpp"
#include "walk/model/pose.hpp"

namespace walk::gait::test {

struct PlanarLegGeometry {
  double segment_m;        // thigh = shank
  double ankle_height_m;   // ankle pitch axis above the sole
};
inline constexpr PlanarLegGeometry kSmallLeg{0.09, 0.025};  // meshes/small/small.urdf
inline constexpr PlanarLegGeometry kAdultLeg{0.32, 0.08};   // meshes/adult/adult.urdf

struct PlanarLeg {
  double knee_rad, ankle_pitch_rad, hip_pitch_rad, hip_to_sole_m;
  bool reachable;
};

// The leg posture that puts the hip-pitch axis at p_WHip with the sole at X_WSole.
inline PlanarLeg planarLeg(const PlanarLegGeometry& g, const Eigen::Vector3d& p_WHip, const Pose& X_WSole) {
  const double L = g.segment_m;
  const Eigen::Vector3d p_WAnkle = X_WSole.p + X_WSole.R.col(2) * g.ankle_height_m;
  const Eigen::Vector3d d_W = p_WHip - p_WAnkle;
  const Eigen::Vector3d d_S = X_WSole.R.transpose() * d_W;
  const double r = d_W.norm();
  PlanarLeg out{};
  out.hip_to_sole_m = (p_WHip - X_WSole.p).norm();
  out.reachable = r < 2 * L;
  const double b = std::acos(std::min(1.0, r / (2 * L)));
  const double yaw = std::atan2(X_WSole.R(1, 0), X_WSole.R(0, 0));
  const double fwd_W = std::cos(yaw) * d_W.x() + std::sin(yaw) * d_W.y();
  out.knee_rad = 2 * b;
  out.ankle_pitch_rad = -(std::atan2(d_S.x(), d_S.z()) + b);
  out.hip_pitch_rad = std::atan2(fwd_W, d_W.z()) - b;
  return out;
}

// Smallest distance to a pitch limit of that leg [rad], or -1 when out of reach or beyond reach_m
// hip-to-sole.
inline double legMargin(const PlanarLegGeometry& g, const Eigen::Vector3d& p_WHip, const Pose& X_WSole, double reach_m) {
  const PlanarLeg p = planarLeg(g, p_WHip, X_WSole);
  if (!p.reachable || p.hip_to_sole_m > reach_m) return -1.0;
  return std::min({p.knee_rad, 2.3 - p.knee_rad, p.ankle_pitch_rad + 1.0, 1.0 - p.ankle_pitch_rad,
                   p.hip_pitch_rad + 1.6, 0.6 - p.hip_pitch_rad});
}

inline Pose flatSole(double x, double z) { return Pose{Eigen::Matrix3d::Identity(), Eigen::Vector3d(x, 0.0, z)}; }

// The q index of a joint by name, -1 when the model has none.
// Hip positions of a DSP feasibility scan: x = x0 + ix dx (ix = 0..nx-1), z = z0 + iz dz
// (iz = 0..nz-1), in the world, y = 0.
struct HipGrid {
  double x0_m, dx_m;
  int nx;
  double z0_m, dz_m;
  int nz;
};
// Over the grid: the largest limit margin of the worse leg (both legs' pitch joints inside their
// limits, hip-to-sole <= reach_m) and how many x columns have a feasible cell.
struct DspRoom {
  double best_margin_rad = -1.0;
  int columns = 0;
};
inline DspRoom dspRoom(const PlanarLegGeometry& g, const HipGrid& grid, const Pose& X_WSoleA, const Pose& X_WSoleB,
                       double reach_m) {
  DspRoom room;
  for (int ix = 0; ix < grid.nx; ++ix) {
    bool any = false;
    for (int iz = 0; iz < grid.nz; ++iz) {
      const Eigen::Vector3d hip(grid.x0_m + grid.dx_m * ix, 0, grid.z0_m + grid.dz_m * iz);
      const double m = std::min(legMargin(g, hip, X_WSoleA, reach_m), legMargin(g, hip, X_WSoleB, reach_m));
      room.best_margin_rad = std::max(room.best_margin_rad, m);
      any = any || m >= 0.0;
    }
    room.columns += any ? 1 : 0;
  }
  return room;
}

inline int qIndex(const Model& m, const std::string& joint) {
  for (int i = 0; i < m.nq(); ++i)
    if (m.bodies[Model::bodyOfQ(i)].joint_name == joint) return i;
  return -1;
}

}  // namespace walk::gait::test
