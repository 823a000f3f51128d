#pragma once
// Body twists from the generalized velocity (velocity propagation along the tree, (2-24)).
//
// For the F-form the root twist follows from the stance sole being held (v_S = 0, w_S = 0):
//   w_WR = -sum_{i in stance chain} z_i q_dot_i
//   v_WR = -w_WR x (p_S - p_R) - sum_{i in stance chain} z_i x (p_S - p_i) q_dot_i
// then, root to leaves, w_B = w_P + z_B q_dot_B and v_B = v_P + w_P x (p_B - p_P) (the joint axis
// passes through the body origin).
#include <vector>

#include <Eigen/Core>

#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/jacobian_root.hpp"

namespace walk {

struct BodyVelocityData {
  explicit BodyVelocityData(const Model& model);
  std::vector<Eigen::Vector3d> w_WB;  // angular velocity of every body, world [rad/s]
  std::vector<Eigen::Vector3d> v_WB;  // linear velocity of every body origin, world [m/s]
};

// v has root.nv(model) entries. Needs `kin` at the current posture. No allocation.
void bodyVelocities(const Model& model, const KinematicsData& kin, const JacobianRoot& root,
                    const Eigen::Ref<const Eigen::VectorXd>& v, BodyVelocityData& data);

}  // namespace walk
