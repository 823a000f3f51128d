#include "walk/sim/joint_limit_constraint.hpp"

#include <cmath>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletCollision/CollisionDispatch/btCollisionObject.h>

#include "walk/sim/joint_coordinate_row.hpp"

namespace walk::sim {

namespace {
constexpr double kImpulseMax = 1e12;    // a limit may push as hard as it takes
constexpr double kMargin_rad = 0.01;    // window beyond the predicted reach
}  // namespace

JointLimitConstraint::JointLimitConstraint(btMultiBody* body, int link, double q_min_rad, double q_max_rad,
                                           const ServoConstraint* servo)
    : btMultiBodyConstraint(body, nullptr, link, -1, 2, /*isUnilateral=*/true, MULTIBODY_CONSTRAINT_LIMIT),
      q_min_(q_min_rad),
      q_max_(q_max_rad),
      servo_(servo) {
  m_maxAppliedImpulse = kImpulseMax;
  finalizeMultiDof();
}

void JointLimitConstraint::finalizeMultiDof() {
  allocateJacobiansMultiDof();
  // Row 0 lower limit: +joint coordinate; row 1 upper limit: -joint coordinate.
  const int offset = 6 + m_bodyA->getLink(m_linkA).m_dofOffset;
  jacobianA(0)[offset] = 1;
  jacobianA(1)[offset] = -1;
  m_numDofsFinalized = m_jacSizeBoth;
}

int JointLimitConstraint::getIslandIdA() const {
  // The island of the joint's own link (a fixed base's collider is static, in no island).
  if (island_collider_ == nullptr) island_collider_ = jointIslandCollider(*m_bodyA, m_linkA);
  return island_collider_ != nullptr ? island_collider_->getIslandTag() : -1;
}

void JointLimitConstraint::addRow(int row, double distance_rad, btMultiBodyConstraintArray& rows,
                                  btMultiBodyJacobianData& data, const btContactSolverInfo& info) {
  const double dt = info.m_timeStep;
  // Allowed velocity along the row: reach the limit at the end of the step, or leave a violation
  // at erp / dt.
  const double v_min = distance_rad >= 0.0 ? -distance_rad / dt : -info.m_erp * distance_rad / dt;
  btMultiBodySolverConstraint& c = rows.expandNonInitializing();
  c.m_solverBodyIdA = data.m_fixedBodyId;  // no rigid bodies on either side
  c.m_solverBodyIdB = data.m_fixedBodyId;
  c.m_orgConstraint = this;
  c.m_orgDofIndex = row;
  // Impulse in [0, max]: the solver raises it only while the row's velocity is below v_min.
  if (response_ != nullptr) {
    response_->update();
    fillJointCoordinateRow(c, data, m_bodyA, m_linkA, jacobianA(row), 6 + m_bodyA->getLink(m_linkA).m_dofOffset,
                           row == 0 ? 1.0 : -1.0, *response_, 0.0, kImpulseMax, v_min);
  } else {
    const btVector3 zero(0, 0, 0);
    fillMultiBodyConstraint(c, data, jacobianA(row), nullptr, zero, zero, zero, zero, /*posError=*/0.0, info, 0.0,
                            kImpulseMax, /*angConstraint=*/false, /*relaxation=*/1.0, /*isFriction=*/false,
                            /*desiredVelocity=*/v_min);
  }
}

void JointLimitConstraint::createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                                                const btContactSolverInfo& info) {
  if (m_numDofsFinalized != m_jacSizeBoth) finalizeMultiDof();
  internalSetAppliedImpulse(0, 0.0);
  internalSetAppliedImpulse(1, 0.0);
  const double dt = info.m_timeStep;
  // The joint can reach a limit this step through its velocity (which already includes this
  // step's unconstrained update), its servo row, and the other rows (the factor 2 and the margin).
  const double servo_dv = servo_ != nullptr ? servo_->maxVelocityChange() : 0.0;
  const double q = m_bodyA->getJointPos(m_linkA);
  const double reach = 2.0 * dt * (std::abs(m_bodyA->getJointVel(m_linkA)) + servo_dv) + kMargin_rad;
  if (q - q_min_ < reach) addRow(0, q - q_min_, rows, data, info);
  if (q_max_ - q < reach) addRow(1, q_max_ - q, rows, data, info);
}

}  // namespace walk::sim
