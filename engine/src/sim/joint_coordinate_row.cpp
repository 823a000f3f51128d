#include "walk/sim/joint_coordinate_row.hpp"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

namespace walk::sim {

void fillJointCoordinateRow(btMultiBodySolverConstraint& row, btMultiBodyJacobianData& data, btMultiBody* body, int link,
                            const btScalar* jacobian, int k, double sign, const MultiBodyResponse& response,
                            double lower_limit, double upper_limit, double desired_velocity) {
  const int ndof = body->getNumDofs() + 6;
  row.m_multiBodyA = body;
  row.m_multiBodyB = nullptr;
  row.m_linkA = link;
  row.m_linkB = -1;
  // The multibody's slot in the solver's delta-velocity vector (shared by all its rows).
  row.m_deltaVelAindex = body->getCompanionId();
  if (row.m_deltaVelAindex < 0) {
    row.m_deltaVelAindex = data.m_deltaVelocities.size();
    body->setCompanionId(row.m_deltaVelAindex);
    data.m_deltaVelocities.resize(data.m_deltaVelocities.size() + ndof);
  }
  row.m_jacAindex = data.m_jacobians.size();
  data.m_jacobians.resize(data.m_jacobians.size() + ndof);
  data.m_deltaVelocitiesUnitImpulse.resize(data.m_deltaVelocitiesUnitImpulse.size() + ndof);
  btScalar* jac = &data.m_jacobians[row.m_jacAindex];
  for (int i = 0; i < ndof; ++i) jac[i] = jacobian[i];
  btScalar* delta = &data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
  response.applyUnit(k, sign, delta);
  // A joint row has no Cartesian normal: the solver's rigid-body terms are zero on both sides.
  const btVector3 zero(0, 0, 0);
  row.m_relpos1CrossNormal = zero;
  row.m_contactNormal1 = zero;
  row.m_relpos2CrossNormal = zero;
  row.m_contactNormal2 = zero;
  row.m_angularComponentA = zero;
  row.m_angularComponentB = zero;
  const double inv_mass = sign * delta[k];  // (M^-1)_kk
  row.m_jacDiagABInv = inv_mass > SIMD_EPSILON ? 1.0 / inv_mass : 0.0;
  const double rel_vel = sign * body->getVelocityVector()[k];
  row.m_friction = 0.0;
  row.m_appliedImpulse = 0.0;
  row.m_appliedPushImpulse = 0.0;
  row.m_rhs = (desired_velocity - rel_vel) * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0.0;
  row.m_cfm = 0.0;
  row.m_lowerLimit = lower_limit;
  row.m_upperLimit = upper_limit;
}

const btCollisionObject* jointIslandCollider(const btMultiBody& body, int link) {
  if (const btMultiBodyLinkCollider* col = body.getLink(link).m_collider) return col;
  for (int i = 0; i < body.getNumLinks(); ++i)
    if (const btMultiBodyLinkCollider* col = body.getLink(i).m_collider) return col;
  return body.getBaseCollider();
}

}  // namespace walk::sim
