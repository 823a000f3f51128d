#pragma once
// COG Jacobian (3-13..3-18): d p_WCog / d(velocity), 3 x root.nv(model).
#include <Eigen/Core>

#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/jacobian_root.hpp"

namespace walk {

// Requires `kin` filled by forwardKinematics* at the current q. J_WCog must be 3 x root.nv(model).
void cogJacobian(const Model& model, const KinematicsData& kin, const JacobianRoot& root,
                 Eigen::Ref<Eigen::MatrixXd> J_WCog);

}  // namespace walk
