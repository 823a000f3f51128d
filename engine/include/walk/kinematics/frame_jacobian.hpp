#pragma once
// Frame Jacobians by the cross-product method (3-5) and the Fixed-Leg-Motion (F-) form (3-6..3-8).
//
// Rows: linear velocity of the frame origin in world, then angular velocity in world.
// Columns: as JacobianRoot says (floating base [v_WR, w_WR, q_dot] or F-form [q_dot]).
//  - joint i that is an ancestor of the frame's body (off the stance chain): [z_i x (p_WF - p_i); z_i]
//  - F-form, joint i of the stance chain that does not carry the frame: [-z_i x (p_WF - p_i); -z_i]
//  - otherwise 0 (in particular the stance sole has zero velocity in the F-form).
// All functions need `kin` filled by forwardKinematics* at the current posture, write every
// entry of the preallocated output, allocate nothing, and throw std::invalid_argument on a bad
// frame / body index or output size.
#include <Eigen/Core>

#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/jacobian_root.hpp"

namespace walk {

// 6 x nv: [linear; angular] velocity of frame `frame`.
void frameJacobian(const Model& model, const KinematicsData& kin, int frame, const JacobianRoot& root,
                   Eigen::Ref<Eigen::MatrixXd> J_WF);

// 3 x nv: linear velocity of the frame origin (the top half of frameJacobian).
void framePositionJacobian(const Model& model, const KinematicsData& kin, int frame, const JacobianRoot& root,
                           Eigen::Ref<Eigen::MatrixXd> Jv_WF);

// 3 x nv: angular velocity of the frame (the bottom half of frameJacobian).
void frameOrientationJacobian(const Model& model, const KinematicsData& kin, int frame, const JacobianRoot& root,
                              Eigen::Ref<Eigen::MatrixXd> Jw_WF);

// The general form behind the three above: a point p_W fixed to body `body`.
enum class JacobianRows { Position, Orientation, Pose };  // 3, 3 or 6 rows
void pointJacobian(const Model& model, const KinematicsData& kin, int body, const Eigen::Vector3d& p_W,
                   const JacobianRoot& root, JacobianRows rows, Eigen::Ref<Eigen::MatrixXd> J);

// 3 x nv: the conventional Jacobian (3-5) of the chain root -> body, rotational rows: the
// angular velocity of the body relative to the root (pelvis), world axes; column z_i for every
// joint between the root and the body, zero for the root twist and all other joints.
// This is J_stance of (3-9)/(3-39): in the F-form the stance sole's own world angular velocity is
// identically zero, so the stance-foot orientation task is the chain's relative rotation
// (equivalently minus the pelvis angular velocity, since the sole is held).
void chainOrientationJacobian(const Model& model, const KinematicsData& kin, int body, const JacobianRoot& root,
                              Eigen::Ref<Eigen::MatrixXd> J_RB);

}  // namespace walk
