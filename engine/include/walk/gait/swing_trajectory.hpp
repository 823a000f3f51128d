// Swing-foot trajectory of one step: from the lift-off sole pose X_start to the landing pose
// X_end over the SSP, with zero velocity (and acceleration) at lift-off and touch-down.
// With tau = t / T in [0, 1] and s(.) the 9th-degree blend of walk::lqsi::smoothStep9:
//   horizontal  p_xy(tau) = p0 + (p1 - p0) s(tau)
//   vertical    rises to z_top over tau in [0, a], stays there, descends to z1 over [1 - a, 1]
//               (each a 9th-degree blend; a = rise_fraction), z_top = swing height above the
//               highest terrain under the foot along the straight path (blocks, stairs)
//   orientation R(tau) = R0 exp(s(tau) log(R0^T R1)): yaw turns smoothly and the sole tilts to
//               the surface normal of the landing point (slopes)
#pragma once

#include <Eigen/Core>

#include "walk/gait/gait_limits.hpp"
#include "walk/model/pose.hpp"
#include "walk/terrain/terrain.hpp"

namespace walk::gait {

struct SwingOptions {
  double rise_fraction = 0.35;  // a above: share of the SSP spent rising (and descending), < 0.5
  int path_samples = 24;        // terrain samples along the straight path for z_top
};

// The top height of the sole origin: swing_height_m above the highest of the start, the end
// and the terrain under the foot rectangle (corners and centre) along the straight path, plus
// how far a tilted sole's corners reach below its origin.
double swingTopHeight(const terrain::Terrain& terrain, const GaitLimits& limits, Side side,
                      const Pose& X_start, const Pose& X_end, double swing_height_m,
                      const SwingOptions& options = {});

class SwingTrajectory {
 public:
  SwingTrajectory(const Pose& X_start, const Pose& X_end, double duration_s, double top_z_m,
                  const SwingOptions& options = {});

  struct State {
    Pose X_WSole;
    Eigen::Vector3d v_WSole = Eigen::Vector3d::Zero();  // linear velocity of the sole origin
    Eigen::Vector3d w_WSole = Eigen::Vector3d::Zero();  // angular velocity, world frame
  };
  // t_s since lift-off, clamped to [0, duration].
  State at(double t_s) const;
  double duration() const { return duration_s_; }
  double topHeight() const { return top_z_m_; }

 private:
  Pose X0_, X1_;
  double duration_s_, top_z_m_, rise_;
  Eigen::Vector3d axis_R01_;  // rotation R0^T R1 as axis (in the start frame) and angle
  double angle_R01_;
};

}  // namespace walk::gait
