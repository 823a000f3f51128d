#pragma once
// Linear and angular momentum Jacobians (3-20..3-37) with the accumulated-inertia recursion.
//
//   P   = J_P  v      linear momentum [kg m/s], world
//   L_G = J_LG v      angular momentum about the robot COG [kg m^2/s], world axes
// with v the generalized velocity of JacobianRoot. Column of joint i: the affected part A
// (the subtree of i, or in the F-form for a stance-chain joint everything above the joint,
// rotating about -z_i) moving with unit rate about z_i through p_i:
//   J_P,i  = z_i x (m_a r_a - m_a p_i)                                  (3-20..3-23)
//   J_LG,i = I_a z_i - (m_a (r_a - c)) x (z_i x (p_i - c))              (3-31..3-36)
// where I_a is the accumulated inertia of A about the COG c (world axes).
// The dissertation accumulates I_a about the part's own COG (3-27..3-30) and takes the orbit
// part about the support point (3-33); both are the same sum re-centred by the parallel-axis
// theorem (3-24). Here the accumulation is about the robot COG c, so the inertia of a
// complement is simply total minus subtree, and shiftAngularMomentumJacobian() moves the
// reference to any point (e.g. the stance ankle, as (3-34)).
#include <vector>

#include <Eigen/Core>

#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/jacobian_root.hpp"

namespace walk {

// Scratch workspace for the momentum Jacobians; sized once from the model.
struct MomentumData {
  explicit MomentumData(const Model& model);
  // I_a of (3-30) re-centred: rotational inertia of the subtree of b about the robot COG,
  // world axes [kg m^2]. Filled by accumulateInertia().
  std::vector<Eigen::Matrix3d> accumulated_inertia_G;
};

// The accumulated-inertia recursion (2-32, 3-24, 3-30): per body R I R^T plus the parallel-axis
// term about the COG, summed leaves to root. Needs `kin` at the current posture.
void accumulateInertia(const Model& model, const KinematicsData& kin, MomentumData& data);

// J_P (3 x nv) and J_LG (3 x nv, about the COG) at the current posture; calls accumulateInertia.
// No allocation; throws std::invalid_argument on a wrong output size.
void momentumJacobians(const Model& model, const KinematicsData& kin, const JacobianRoot& root,
                       MomentumData& data, Eigen::Ref<Eigen::MatrixXd> J_P, Eigen::Ref<Eigen::MatrixXd> J_LG);

// Angular momentum about another point r: L_r = L_G + (c - r) x P, hence
// J_Lr = J_LG + [c - r]x J_P. In place: J_L holds J_LG on entry and J_Lr on return.
inline void shiftAngularMomentumJacobian(const Eigen::Vector3d& p_WCog, const Eigen::Vector3d& p_Wref,
                                         const Eigen::Ref<const Eigen::MatrixXd>& J_P,
                                         Eigen::Ref<Eigen::MatrixXd> J_L) {
  const Eigen::Vector3d d = p_WCog - p_Wref;
  for (Eigen::Index c = 0; c < J_L.cols(); ++c) {
    const Eigen::Vector3d p = J_P.block<3, 1>(0, c);
    J_L.block<3, 1>(0, c) += d.cross(p);
  }
}

}  // namespace walk
