// What the whole-body motion of a walk plan does to the ground: joint velocities and
// accelerations by central differences of the IK solution, Newton-Euler with the stance foot as
// the base (2.4.2), the total ground wrench, the true ZMP of the multibody motion (not the point
// mass) and its margin inside the support polygon.
//
// True ZMP: the total ground wrench (f, n about the stance sole origin p_S) is moved to the
// point p on the horizontal plane z = p_z (the reference ZMP's height, the ground under the
// support) where its horizontal moment vanishes:
//   d = p_S - p,  d_z = p_S,z - p_z,   d_x = (n_y + d_z f_x) / f_z,   d_y = (d_z f_y - n_x) / f_z.
// The total wrench is the same however it is shared between the feet, so in DSP the stance-foot
// Newton-Euler gives the ZMP of both feet together. Support polygon (projected on x, y): the
// stance foot's rectangle in SSP, the convex hull of both feet in DSP.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/model/model.hpp"

namespace walk::gait {

struct WalkDynamics {
  std::vector<Eigen::Vector3d> p_WZmp;          // true ZMP per sample
  std::vector<double> support_margin_m;         // signed distance inside the support polygon (< 0: outside)
  std::vector<double> yaw_moment_Nm;            // n_z of the ground on the stance foot about its sole origin
  std::vector<double> free_yaw_moment_Nm;       // n_z about the true ZMP
  std::vector<Eigen::VectorXd> tau;             // joint torques per sample
};

// Needs plan.size() == gait.samples.size() >= 3 (central differences; the end samples copy their
// neighbours' derivatives). Throws std::invalid_argument otherwise.
WalkDynamics walkDynamics(const Model& model, const GaitLimits& limits, const GaitTrajectory& gait, const WalkPlan& plan);

// Signed distance of p_W (x, y) inside the support polygon of gait sample s (< 0: outside): the
// stance foot's rectangle in SSP, the hull of both feet in DSP (a heel-lifted foot by its toe
// line only) - the polygon walkDynamics measures the true ZMP's margin in.
double supportPolygonMargin(const GaitLimits& limits, const GaitSample& s, const Eigen::Vector2d& p_W);

// The support polygon of gait sample s itself (x, y): the convex hull, counter-clockwise, of the
// same corners supportPolygonMargin measures in.
std::vector<Eigen::Vector2d> supportPolygon(const GaitLimits& limits, const GaitSample& s);

// Convex hull of points (x, y), counter-clockwise, collinear points dropped (Andrew's monotone chain).
std::vector<Eigen::Vector2d> convexHull(std::vector<Eigen::Vector2d> points);

// Signed distance from p to the convex hull of `points` (x, y): > 0 inside.
double signedDistanceToHull(std::vector<Eigen::Vector2d> points, const Eigen::Vector2d& p);

}  // namespace walk::gait
