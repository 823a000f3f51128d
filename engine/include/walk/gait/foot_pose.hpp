// Pose of a foot placed on the terrain: the sole frame at (x, y, z) with its z axis along the
// surface normal there and its x axis the heading `yaw` projected onto the surface (slopes).
#pragma once

#include <array>
#include <vector>

#include "walk/gait/footstep_plan.hpp"
#include "walk/model/pose.hpp"
#include "walk/terrain/terrain.hpp"

namespace walk::gait {

// Rotation with z along unit_normal_W and x along (cos yaw, sin yaw, 0) projected onto the plane.
Eigen::Matrix3d surfaceAlignedRotation(const Eigen::Vector3d& unit_normal_W, double yaw_rad);

// The sole pose of a placement: the normal of the support under (x, y) at the placement's height.
Pose footPose(const FootPlacement& placement, const terrain::Terrain& terrain);

// Sole poses of the feet after each step: footholds[0] = initial feet, footholds[i + 1] = after
// step i (the moving foot at its landing pose, the other unchanged). Indexed by index(Side).
using Footholds = std::vector<std::array<Pose, 2>>;
Footholds resolveFootholds(const FootstepPlan& plan, const std::array<FootPlacement, 2>& initial_feet);

// The largest change of sole height [m] at a step: between the foot's landing pose and the pose it
// left or the other (stance) foot, over all steps of `footholds` (0 for fewer than two entries).
double largestStepHeightChange_m(const Footholds& footholds);

// Heading of a rotation: the yaw of its x axis projected on the horizontal plane.
double headingOf(const Eigen::Matrix3d& R_WF);

}  // namespace walk::gait
