#include "walk/sim/servo_constraint.hpp"

#include <cmath>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>

#include "walk/sim/joint_coordinate_row.hpp"

namespace walk::sim {

ServoConstraint::ServoConstraint(btMultiBody* body, int link)
    // Body B is null: the generalized impulse e_j already acts on the joint's child and parent,
    // and a row on one body costs half of a row on (body, body) in setup and in every iteration.
    : btMultiBodyConstraint(body, nullptr, link, -1, 1, /*isUnilateral=*/false, MULTIBODY_CONSTRAINT_1DOF_JOINT_MOTOR) {
  m_maxAppliedImpulse = 0.0;
  finalizeMultiDof();  // sizes the Jacobians and the applied-impulse slots
}

void ServoConstraint::setTarget(double v_ref_rad_s, double damping_Nms, double effort_max_Nm) {
  v_ref_ = v_ref_rad_s;
  damping_ = damping_Nms;
  effort_max_ = effort_max_Nm;
}

void ServoConstraint::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  // The joint coordinate: 1 at the joint's DOF (after the 6 base DOF).
  jacobianA(0)[6 + m_bodyA->getLink(m_linkA).m_dofOffset] = 1;
  m_numDofsFinalized = m_jacSizeBoth;
}

int ServoConstraint::getIslandIdA() const {
  // The island of the joint's own link (a fixed base's collider is static, in no island).
  if (island_collider_ == nullptr) island_collider_ = jointIslandCollider(*m_bodyA, m_linkA);
  return island_collider_ != nullptr ? island_collider_->getIslandTag() : -1;
}

int ServoConstraint::getIslandIdB() const { return getIslandIdA(); }

void ServoConstraint::createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                                           const btContactSolverInfo& info) {
  if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
  internalSetAppliedImpulse(0, 0.0);
  max_dv_ = 0.0;
  const double dt = info.m_timeStep;
  if (damping_ > 0.0 && effort_max_ > 0.0) {
    const double max_impulse = effort_max_ * dt;
    btMultiBodySolverConstraint& c = rows.expandNonInitializing();
    c.m_solverBodyIdA = data.m_fixedBodyId;
    c.m_solverBodyIdB = data.m_fixedBodyId;
    c.m_orgConstraint = this;
    c.m_orgDofIndex = 0;
    if (response_ != nullptr) {
      response_->update();
      fillJointCoordinateRow(c, data, m_bodyA, m_linkA, jacobianA(0), 6 + m_bodyA->getLink(m_linkA).m_dofOffset, 1.0,
                             *response_, -max_impulse, max_impulse, v_ref_);
    } else {
      const btVector3 zero(0, 0, 0);
      fillMultiBodyConstraint(c, data, jacobianA(0), nullptr, zero, zero, zero, zero, /*posError=*/0.0, info,
                              -max_impulse, max_impulse, /*angConstraint=*/false, /*relaxation=*/1.0,
                              /*isFriction=*/false, /*desiredVelocity=*/v_ref_);
    }
    // fillMultiBodyConstraint made a hard velocity constraint: m_jacDiagABInv = 1 / (M^-1)_jj and
    // m_rhs = (v_ref - qd_free) m_jacDiagABInv. Soften it with the compliance c = 1 / (C dt): the
    // solver's fixed point m_rhs - m_cfm lambda - (M^-1)_jj lambda m_jacDiagABInv = 0 then gives
    // lambda = (v_ref - qd_free) / ((M^-1)_jj + c).
    if (c.m_jacDiagABInv > 0.0) {
      const double inv_mass = 1.0 / c.m_jacDiagABInv;
      max_dv_ = max_impulse * inv_mass;
      const double velocity_error = c.m_rhs * inv_mass;
      const double compliance = 1.0 / (damping_ * dt);
      c.m_jacDiagABInv = 1.0 / (inv_mass + compliance);
      c.m_rhs = velocity_error * c.m_jacDiagABInv;
      c.m_cfm = compliance * c.m_jacDiagABInv;
    }
  }

}

}  // namespace walk::sim
