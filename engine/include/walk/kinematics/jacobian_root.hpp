#pragma once
// What a Jacobian's columns are: the floating-base form or the Fixed-Leg-Motion (F-) form.
//
//  - FloatingBase: nv = 6 + nq columns, [v_WR (3), w_WR (3), q_dot (nq)]: the root (pelvis)
//    twist in world (linear velocity of the root origin, angular velocity), then the joints.
//  - FixedFoot(stance): nv = nq columns: the sole of `stance` is fixed in world and the root
//    moves with the stance-leg joints (3-6..3-8). Switching the stance foot rebuilds nothing.
#include "walk/model/model.hpp"

namespace walk {

struct JacobianRoot {
  enum class Kind { FloatingBase, FixedFoot };
  Kind kind = Kind::FloatingBase;
  Side stance = Side::Left;

  static constexpr JacobianRoot floatingBase() { return {Kind::FloatingBase, Side::Left}; }
  static constexpr JacobianRoot fixedFoot(Side s) { return {Kind::FixedFoot, s}; }
  bool isFixedFoot() const { return kind == Kind::FixedFoot; }
  int nv(const Model& model) const { return isFixedFoot() ? model.nq() : model.nq() + 6; }
};

}  // namespace walk
