// Leg reach for a COG target: where the hip-pitch axis of a leg is when the COG is at p_WCog
// (pelvis upright, heading yaw, the hips at their zero-posture offset from the COG,
// GaitLimits::p_CogLeftHip), and the highest COG height at which a supporting leg still reaches
// its sole with hip-to-sole <= GaitLimits::max_hip_to_sole_m (the knee-bend margin).
#pragma once

#include <Eigen/Core>

#include "walk/gait/gait_limits.hpp"
#include "walk/model/pose.hpp"

namespace walk::gait {

Eigen::Vector3d hipPosition(const GaitLimits& limits, Side leg, const Eigen::Vector3d& p_WCog, double yaw_rad);

// |hip - sole| of `leg` for the COG at p_WCog.
double hipToSoleDistance(const GaitLimits& limits, Side leg, const Eigen::Vector3d& p_WSole,
                         const Eigen::Vector3d& p_WCog, double yaw_rad);

// Highest c_z with |hip - sole| <= limits.max_hip_to_sole_m for the COG over p_WCog_xy; -inf when
// the sole is horizontally beyond that reach, +inf when limits.max_hip_to_sole_m <= 0 (no check).
double maxCogHeightForReach(const GaitLimits& limits, Side leg, const Eigen::Vector3d& p_WSole,
                            const Eigen::Vector2d& p_WCog_xy, double yaw_rad);

}  // namespace walk::gait
