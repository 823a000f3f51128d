#pragma once
// Reverse-mode derivative of the Newton-Euler pass (walk/dynamics/newton_euler.hpp, 2-19..2-28)
// with the stance foot fixed: given tau_bar (nq), the vector-Jacobian products
//   q_bar = tau_bar^T d tau/dq,   qd_bar = tau_bar^T d tau/dq_dot,   qdd_bar = tau_bar^T d tau/dq_ddot.
// This is the adjoint form of (5-19..5-31): instead of pushing d/dC_z through every vector of the
// recursion (one pass per direction), one backward sweep gives the derivative for every joint.
//
// Sweeps (slots of the re-rooted tree, walk/dynamics/rerooted_tree.hpp):
//   1. adjoint of the backward force pass (2-27, 2-28), base to leaves: F_bar, N_bar per slot;
//   2. adjoint of the forward pass (2-19..2-26), leaves to base: w_bar, alpha_bar, a_bar, and the
//      adjoints of the geometry (joint axes z, pivots, COM points, world inertias R I R^T);
//   3. geometry to q: rotating joint i turns its whole subtree about z_i through its pivot (5-19,
//      5-20, 5-29..5-31), so q_bar_i = z_i . (sum over the subtree of p x p_bar + z x z_bar + t(I_bar)
//      - p_i x sum p_bar), accumulated leaves to base in one sweep.
// Needs the NewtonEulerData of the forward pass at the same (q, q_dot, q_ddot). No allocation.
#include <vector>

#include <Eigen/Core>

#include "walk/dynamics/newton_euler.hpp"

namespace walk::cog_opt {

struct NewtonEulerAdjointData {
  explicit NewtonEulerAdjointData(const Model& model);
  std::vector<Eigen::Vector3d> F_bar, N_bar, w_bar, alpha_bar, aO_bar, P_bar, Pc_bar, z_bar, r_bar, acc_A, acc_B;
  std::vector<Eigen::Matrix3d> I_bar;
};

// q_bar, qd_bar, qdd_bar (nq) are overwritten.
void newtonEulerAdjointFixedFoot(const Model& model, const KinematicsData& kin, const Eigen::Ref<const Eigen::VectorXd>& q_dot,
                                 const Eigen::Ref<const Eigen::VectorXd>& q_ddot, Side stance, const NewtonEulerData& data,
                                 const Eigen::Ref<const Eigen::VectorXd>& tau_bar, NewtonEulerAdjointData& ad,
                                 Eigen::Ref<Eigen::VectorXd> q_bar, Eigen::Ref<Eigen::VectorXd> qd_bar,
                                 Eigen::Ref<Eigen::VectorXd> qdd_bar);

}  // namespace walk::cog_opt
