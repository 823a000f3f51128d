#pragma once
// Where to put the robot so that it stands: the pelvis pose for joint positions q with both soles
// on the support height (the lower sole exactly on it), the midpoint between the soles at
// feet_center_xy_m, heading along +x. Uses forwardKinematicsFixedFoot (left sole placed level),
// so a posture whose soles are level (symmetric legs) stands flat on both feet.
#include <Eigen/Core>

#include "walk/model/model.hpp"

namespace walk::sim {

struct StandingPlacement {
  Pose X_WPelvis;
  Pose X_WSole[2];       // sole poses, indexed by index(Side)
  double pelvis_height_m = 0.0;  // pelvis origin above the support
};

// Throws std::invalid_argument when the model has no legs or q has the wrong size.
StandingPlacement standingPlacement(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q,
                                    const Eigen::Vector2d& feet_center_xy_m = Eigen::Vector2d::Zero(),
                                    double support_z_m = 0.0);

// A slightly crouched standing posture for the shipped robots: hip pitch -c, knee 2c, ankle pitch
// -c (legs of Fig. 2-4), every other joint at 0 clamped into its limits with a 0.05 rad margin.
Eigen::VectorXd crouchedPosture(const Model& model, double crouch_rad = 0.25);

}  // namespace walk::sim
