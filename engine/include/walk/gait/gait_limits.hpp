// The robot's limits that a footstep plan is checked against, derived from the walk::Model at
// the zero posture (straight legs, forward kinematics with the pelvis at the origin).
#pragma once

#include <Eigen/Core>
#include <limits>
#include <string>

#include "walk/gait/capability_envelope.hpp"
#include "walk/model/model.hpp"

namespace walk::gait {

// Factors that turn the measured geometry into limits (dimensionless unless named).
struct GaitLimitFactors {
  // Lowest hip height while walking as a fraction of the leg length: the reach of one leg is
  // sqrt(L^2 - (f L)^2) ahead of or behind its hip, two legs span twice that.
  double min_hip_height_fraction = 0.9;
  double max_step_up_fraction = 0.3;      // |dz| between the feet <= this x leg length
  double max_swing_height_fraction = 0.4; // swing height <= this x leg length
  double min_lateral_separation_fraction = 0.5;  // of the hip width, sole to sole, in the stance frame
  double max_relative_yaw_rad = 0.8;      // |yaw difference| between the feet
  double min_cog_height_fraction = 0.6;   // c_z - p_z >= this x the zero-posture COG height
  // Hip-pitch axis to sole of a supporting leg <= this x leg length: the knee keeps a bend
  // margin (a straight knee is singular and on its limit).
  double max_leg_extension_fraction = 0.93;
  // A gait whose supporting leg needs more than this x leg length at any sample is rejected
  // (the IK cannot hold both feet and the COG there).
  double reject_leg_extension_fraction = 0.97;
  // How far a foot's toe may reach beyond the edge of its support, over a drop, as a fraction of
  // the foot length: the part of the sole that bears weight still holds the centre and the sole
  // frame, and the step down from it is shorter by as much. The small robot's foot is half its leg
  // long: with the toe held back of a 4 cm ledge the step over it was 0.12 m (0.58 L) and the
  // landing leg straightened, the trailing ankle on its limit (docs/SCENARIOS.md "Toe over the edge").
  // 0: the toe stays on its support; a robot profile's toe_overhang sets both factors (the small
  // robot's: 0.2 and 0.6).
  double max_toe_overhang_foot_lengths = 0.0;
  // ... only over a drop deeper than this x the step-height limit (the route planner's high risers,
  // RoutePlannerOptions::step_up_from_beside_fraction): over shallower drops the step with the toe
  // held back is short enough, and with the toe over the edge 7 of the 19 grid walks of the small
  // robot fell (3 cm steps down, a plank, a 12-degree ramp's crest).
  double toe_overhang_min_drop_fraction = 0.6;
  // Foot rectangle (sole frame) when the foot has no collision mesh.
  double fallback_foot_length_m = 0.10, fallback_foot_width_m = 0.06;
};

struct GaitLimits {
  std::string robot;                    // Model::name
  double leg_length_m = 0.0;            // hip-pitch axis to sole at the zero posture
  double hip_width_m = 0.0;             // between the left and right hip-pitch joints (y)
  Eigen::Vector2d p_PelvisLeftSole_xy = Eigen::Vector2d::Zero();   // zero-posture soles under the pelvis
  Eigen::Vector2d p_PelvisRightSole_xy = Eigen::Vector2d::Zero();
  // Foot rectangle in the sole frame: [x_min, x_max] x [y_min, y_max] (left foot; the right is
  // mirrored in y).
  Eigen::Vector2d foot_min_S = Eigen::Vector2d::Zero(), foot_max_S = Eigen::Vector2d::Zero();
  double zero_posture_cog_height_m = 0.0;  // COG above the soles, straight legs
  // The shank at the zero posture (left leg): ankle-pitch axis above the sole and ahead of the
  // sole frame (x), knee-pitch axis to ankle-pitch axis, and how far the shank's collision geometry
  // reaches in front of the knee-ankle line (0 without meshes). The route planner keeps a stance
  // shank clear of a riser ahead of the foot (RoutePlannerOptions::stance_shank_lean_rad).
  double ankle_height_m = 0.0, ankle_ahead_of_sole_m = 0.0, shank_length_m = 0.0, shank_front_m = 0.0;
  double top_above_cog_m = 0.0;            // top of the robot above its COG (head room)
  // Half the body's width: its collision geometry's farthest point from the middle of the feet,
  // across (|y|, arms included) at the zero posture (RobotFacts::collision_half_width_m); without
  // collision geometry, the hip width (half a hip width beyond the hips).
  double body_half_width_m = 0.0;
  // Hip-pitch axes relative to the COG at the zero posture (pelvis heading frame): where the
  // hips are for a COG target (the pelvis upright, the COG carried with it).
  Eigen::Vector3d p_CogLeftHip = Eigen::Vector3d::Zero(), p_CogRightHip = Eigen::Vector3d::Zero();
  // Derived limits:
  double max_step_reach_m = 0.0;           // sole-to-sole distance (3D) from the stance foot
  double max_step_up_m = 0.0;
  double max_swing_height_m = 0.0;
  double min_lateral_separation_m = 0.0;
  double max_relative_yaw_rad = 0.0;
  double min_cog_height_m = 0.0;           // lower bound of c_z - p_z
  double max_cog_height_m = 0.0;           // upper bound of c_z - p_z (zero-posture COG height)
  double max_hip_to_sole_m = 0.0;          // max_leg_extension_fraction x leg length (0: no reach cap)
  double reject_hip_to_sole_m = 0.0;       // reject_leg_extension_fraction x leg length (0: no check)
  double max_toe_overhang_m = 0.0;         // max_toe_overhang_foot_lengths x foot length (0: none)
  double toe_overhang_min_drop_m = 0.0;    // toe_overhang_min_drop_fraction x max_step_up_m
  // A step down deeper than this lands with the route planner's wider step-down edge margin, as
  // one down a high riser does (RobotProfile::step_down_margin_min_drop_leg_fraction x leg length;
  // infinity without it: high risers only).
  double wide_step_down_margin_min_drop_m = std::numeric_limits<double>::infinity();
  // The terrain the robot is known to walk (capability_envelope.hpp): the profile's `envelope:`,
  // else derived: steps up and down max_step_up_m, ramps 15 degrees (at most half the smaller
  // ankle-pitch limit), treads 1.1 foot lengths, overhead clearance min COG height + top above
  // the COG + 1 cm (the route planner's head room), mean ZMP error a third of the foot width.
  CapabilityEnvelope envelope;

  double footLength() const { return foot_max_S.x() - foot_min_S.x(); }
  double footWidth() const { return foot_max_S.y() - foot_min_S.y(); }
  // Centre of the foot rectangle in the sole frame of `side` (the right foot mirrored).
  Eigen::Vector2d footCenter(Side side) const;
  Eigen::Vector2d footMin(Side side) const;
  Eigen::Vector2d footMax(Side side) const;
};

// Needs a model with legs (Model::hasLegs). The foot size comes from the bounding box of the
// foot body's collision meshes in the sole frame (loaded with assimp), else from the fallback;
// the head room from the visual/collision meshes (RobotFacts::standing_height_m).
// Throws ModelError naming the problem.
GaitLimits gaitLimitsFromModel(const Model& model, const GaitLimitFactors& factors = {});

}  // namespace walk::gait
