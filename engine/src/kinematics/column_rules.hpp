#pragma once
// Internal: the column rules shared by every Jacobian of chapter 3 (not a public header).
//
// Column of joint i (body i, q index i - 1) for a quantity carried by the bodies of a set:
//  - conventional / floating-base form (3-5): the bodies that move are the subtree of i, and
//    they rotate about +z_i through p_i;
//  - Fixed-Leg-Motion form (3-6..3-8, 3-18, 3-23, 3-36) for a joint of the stance chain
//    (every body from the root down to the stance foot): the stance sole is held, so the rest
//    of the robot (everything NOT in the subtree of i) rotates about -z_i through p_i.
#include <stdexcept>
#include <string>

#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/jacobian_root.hpp"
#include "walk/model/model.hpp"

namespace walk::detail {

// First column of the joints: 6 after the root twist in the floating-base form, else 0.
inline int jointColumnOffset(const JacobianRoot& root) { return root.isFixedFoot() ? 0 : 6; }

// The foot body held by the F-form, or -1 in the floating-base form.
inline int heldFootBody(const Model& model, const JacobianRoot& root, const char* who) {
  if (!root.isFixedFoot()) return -1;
  if (!model.hasLegs())
    throw std::invalid_argument(std::string(who) + ": robot '" + model.name +
                                "' has no legs, so it has no Fixed-Leg-Motion (F-) form");
  return model.legs[index(root.stance)].foot_body;
}

// True when joint i lies on the stance chain (root .. stance foot) of the F-form.
inline bool onStanceChain(const Model& model, int held_foot, int i) {
  return held_foot >= 0 && model.inSubtree(i, held_foot);
}

inline void checkJacobianSize(const char* who, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
                              Eigen::Index want_cols) {
  if (rows != want_rows || cols != want_cols)
    throw std::invalid_argument(std::string(who) + ": output is " + std::to_string(rows) + " x " +
                                std::to_string(cols) + ", expected " + std::to_string(want_rows) + " x " +
                                std::to_string(want_cols));
}

// The nonzero entries of pointJacobian / chainOrientationJacobian, written into rows of a J
// that the caller has already zeroed (lin_row / ang_row < 0: those rows are not wanted).
// The global assembly zeroes its whole (contiguous) matrix once instead of block by block.
void pointJacobianNonzeros(const Model& model, const KinematicsData& kin, int body, const Eigen::Vector3d& p_W,
                           const JacobianRoot& root, Eigen::Ref<Eigen::MatrixXd> J, int lin_row, int ang_row);
void chainOrientationNonzeros(const Model& model, const KinematicsData& kin, int body, const JacobianRoot& root,
                              Eigen::Ref<Eigen::MatrixXd> J);

}  // namespace walk::detail
