#include "walk/sim/shared_response_solver.hpp"

#include <algorithm>
#include <cmath>

#include <BulletCollision/NarrowPhaseCollision/btPersistentManifold.h>
#include <BulletDynamics/Dynamics/btRigidBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

// Bullet (Debian's, portable x86-64) multiplies and adds separately; with -march=native
// (WALK_NATIVE) the compiler could fuse this file's copies of its sums into FMAs and round
// differently. Keep them unfused.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("fp-contract=off")
#endif

namespace walk::sim {

void SharedResponseSolver::setResponse(MultiBodyResponse* response) {
  response_ = response;
  // Room for the rows of a step (a servo and two limit rows per joint, three rows per contact
  // point, 8 points per link) so that the step's lists of Jacobian entries do not grow mid-walk.
  const int dofs = response != nullptr ? response->size() : 64;
  const int rows = 3 * dofs + 3 * 8 * dofs;
  non_contact_entries_.reserve(3 * dofs);
  normal_entries_.reserve(8 * dofs);
  friction_entries_.reserve(16 * dofs);
  nz_.reserve(static_cast<std::size_t>(rows) * 16);
}

bool SharedResponseSolver::sharedEligible(const btPersistentManifold& manifold) {
  if (response_ == nullptr) return false;
  const btMultiBodyLinkCollider* a = btMultiBodyLinkCollider::upcast(manifold.getBody0());
  const btMultiBodyLinkCollider* b = btMultiBodyLinkCollider::upcast(manifold.getBody1());
  if ((a != nullptr) == (b != nullptr)) return false;  // none or two multibodies
  if ((a != nullptr ? a->m_multiBody : b->m_multiBody) != response_->body()) return false;
  // The other side must be fixed in the solver: a static or fixed body has no btRigidBody there.
  const btCollisionObject* other = a != nullptr ? manifold.getBody1() : manifold.getBody0();
  // (getOrInitSolverBody gives a moving rigid body or a kinematic one its own solver body.)
  const btRigidBody* rb = btRigidBody::upcast(other);
  if (rb != nullptr && (rb->getInvMass() != 0 || rb->isKinematicObject())) return false;
  for (int j = 0; j < manifold.getNumContacts(); ++j) {
    const btManifoldPoint& cp = manifold.getContactPoint(j);
    if (cp.m_combinedSpinningFriction > 0 || cp.m_combinedRollingFriction > 0) return false;
  }
  return true;
}

void SharedResponseSolver::convertContacts(btPersistentManifold** manifolds, int num_manifolds,
                                           const btContactSolverInfo& info) {
  // Bullet's btMultiBodyConstraintSolver::convertContacts, manifold by manifold, in order.
  for (int i = 0; i < num_manifolds; ++i) {
    btPersistentManifold* manifold = manifolds[i];
    const bool a = btMultiBodyLinkCollider::upcast(manifold->getBody0()) != nullptr;
    const bool b = btMultiBodyLinkCollider::upcast(manifold->getBody1()) != nullptr;
    if (!a && !b)
      convertContact(manifold, info);
    else if (sharedEligible(*manifold))
      convertSharedContact(*manifold, info);
    else
      convertMultiBodyContact(manifold, info);
  }
  createNonContactRows(info);
  if (verify_) verifyResponses();
}

void SharedResponseSolver::convertSharedContact(btPersistentManifold& manifold, const btContactSolverInfo& info) {
  btCollisionObject* obj0 = const_cast<btCollisionObject*>(manifold.getBody0());
  btCollisionObject* obj1 = const_cast<btCollisionObject*>(manifold.getBody1());
  for (int j = 0; j < manifold.getNumContacts(); ++j) {
    btManifoldPoint& cp = manifold.getContactPoint(j);
    if (cp.getDistance() > manifold.getContactProcessingThreshold()) {
      // No row: reset the warm-start data, as Bullet does.
      cp.m_appliedImpulse = 0;
      cp.m_prevRHS = 0;
      continue;
    }
    const int friction_index = m_multiBodyNormalContactConstraints.size();
    btMultiBodySolverConstraint& normal =
        addSharedRow(m_multiBodyNormalContactConstraints, manifold, cp, cp.m_normalWorldOnB, false, -1, info);
    normal.m_frictionIndex = m_multiBodyFrictionContactConstraints.size();
    // Friction directions orthogonal to the normal (btPlaneSpace1), Bullet's default; or the
    // directions and motions a contact callback cached on the point.
    btPlaneSpace1(cp.m_normalWorldOnB, cp.m_lateralFrictionDir1, cp.m_lateralFrictionDir2);
    cp.m_lateralFrictionDir1.normalize();
    cp.m_lateralFrictionDir2.normalize();
    const bool two = (info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) != 0;
    if (!(info.m_solverMode & SOLVER_ENABLE_FRICTION_DIRECTION_CACHING) ||
        !(cp.m_contactPointFlags & BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED)) {
      applyAnisotropicFriction(obj0, cp.m_lateralFrictionDir1, btCollisionObject::CF_ANISOTROPIC_FRICTION);
      applyAnisotropicFriction(obj1, cp.m_lateralFrictionDir1, btCollisionObject::CF_ANISOTROPIC_FRICTION);
      addSharedRow(m_multiBodyFrictionContactConstraints, manifold, cp, cp.m_lateralFrictionDir1, true, friction_index,
                   info);
      if (two) {
        applyAnisotropicFriction(obj0, cp.m_lateralFrictionDir2, btCollisionObject::CF_ANISOTROPIC_FRICTION);
        applyAnisotropicFriction(obj1, cp.m_lateralFrictionDir2, btCollisionObject::CF_ANISOTROPIC_FRICTION);
        addSharedRow(m_multiBodyFrictionContactConstraints, manifold, cp, cp.m_lateralFrictionDir2, true,
                     friction_index, info);
      }
      if (two && (info.m_solverMode & SOLVER_DISABLE_VELOCITY_DEPENDENT_FRICTION_DIRECTION))
        cp.m_contactPointFlags |= BT_CONTACT_FLAG_LATERAL_FRICTION_INITIALIZED;
    } else {
      addSharedRow(m_multiBodyFrictionContactConstraints, manifold, cp, cp.m_lateralFrictionDir1, true, friction_index,
                   info);
      if (two)
        addSharedRow(m_multiBodyFrictionContactConstraints, manifold, cp, cp.m_lateralFrictionDir2, true,
                     friction_index, info);
      // `normal` may have moved if the array grew: index it again.
      btMultiBodySolverConstraint& n = m_multiBodyNormalContactConstraints[friction_index];
      n.m_appliedImpulse = 0.0;
      n.m_appliedPushImpulse = 0.0;
    }
  }
}

btMultiBodySolverConstraint& SharedResponseSolver::addSharedRow(btMultiBodyConstraintArray& rows,
                                                                btPersistentManifold& manifold, btManifoldPoint& cp,
                                                                const btVector3& normal, bool is_friction,
                                                                int friction_index, const btContactSolverInfo& info) {
  const btMultiBodyLinkCollider* fa = btMultiBodyLinkCollider::upcast(manifold.getBody0());
  const btMultiBodyLinkCollider* fb = btMultiBodyLinkCollider::upcast(manifold.getBody1());
  btCollisionObject* obj0 = const_cast<btCollisionObject*>(manifold.getBody0());
  btCollisionObject* obj1 = const_cast<btCollisionObject*>(manifold.getBody1());
  // Solver bodies first: getOrInitSolverBody may grow the pool, never the row arrays.
  const int id_a = fa != nullptr ? -1 : getOrInitSolverBody(*obj0, info.m_timeStep);
  const int id_b = fb != nullptr ? -1 : getOrInitSolverBody(*obj1, info.m_timeStep);
  btMultiBodySolverConstraint& row = rows.expandNonInitializing();
  row.m_orgConstraint = nullptr;
  row.m_orgDofIndex = -1;
  if (is_friction) row.m_frictionIndex = friction_index;
  row.m_solverBodyIdA = id_a;
  row.m_solverBodyIdB = id_b;
  row.m_multiBodyA = fa != nullptr ? fa->m_multiBody : nullptr;
  row.m_linkA = fa != nullptr ? fa->m_link : -1;
  row.m_multiBodyB = fb != nullptr ? fb->m_multiBody : nullptr;
  row.m_linkB = fb != nullptr ? fb->m_link : -1;
  row.m_originalContactPoint = &cp;
  setupSharedRow(row, normal, cp, info, is_friction);
  ++shared_contact_rows_;
  return row;
}

void SharedResponseSolver::setupSharedRow(btMultiBodySolverConstraint& row, const btVector3& normal, btManifoldPoint& cp,
                                          const btContactSolverInfo& info, bool is_friction) {
  // One side is the multibody (A or B), the other a fixed solver body that takes no impulse.
  const bool on_a = row.m_multiBodyA != nullptr;
  btMultiBody* mb = on_a ? row.m_multiBodyA : row.m_multiBodyB;
  const int link = on_a ? row.m_linkA : row.m_linkB;
  const btVector3& p_mb = on_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB();
  const btVector3& p_fixed = on_a ? cp.getPositionWorldOnB() : cp.getPositionWorldOnA();
  const btVector3 n_mb = on_a ? normal : -normal;  // the direction the row measures on the multibody
  const btSolverBody& fixed = m_tmpSolverBodyPool[on_a ? row.m_solverBodyIdB : row.m_solverBodyIdA];

  const double relaxation = info.m_sor;
  double cfm, erp;
  if (is_friction) {
    cfm = info.m_frictionCFM;
    erp = info.m_frictionERP;
  } else {
    cfm = info.m_globalCfm;
    erp = info.m_erp2;
    if ((cp.m_contactPointFlags & BT_CONTACT_FLAG_HAS_CONTACT_CFM) || (cp.m_contactPointFlags & BT_CONTACT_FLAG_HAS_CONTACT_ERP)) {
      if (cp.m_contactPointFlags & BT_CONTACT_FLAG_HAS_CONTACT_CFM) cfm = cp.m_contactCFM;
      if (cp.m_contactPointFlags & BT_CONTACT_FLAG_HAS_CONTACT_ERP) erp = cp.m_contactERP;
    } else if (cp.m_contactPointFlags & BT_CONTACT_FLAG_CONTACT_STIFFNESS_DAMPING) {
      double denom = info.m_timeStep * cp.m_combinedContactStiffness1 + cp.m_combinedContactDamping1;
      if (denom < SIMD_EPSILON) denom = SIMD_EPSILON;
      cfm = 1.0 / denom;
      erp = info.m_timeStep * cp.m_combinedContactStiffness1 / denom;
    }
  }
  cfm *= 1.0 / info.m_timeStep;

  // The multibody side: Jacobian of the point along n_mb, its response from the shared M^-1.
  const int ndof = mb->getNumDofs() + 6;
  const btVector3 rel_pos = p_mb - (link < 0 ? mb->getBasePos() : mb->getLink(link).m_cachedWorldTransform.getOrigin());
  int& delta_index = on_a ? row.m_deltaVelAindex : row.m_deltaVelBindex;
  int& jac_index = on_a ? row.m_jacAindex : row.m_jacBindex;
  delta_index = mb->getCompanionId();
  if (delta_index < 0) {
    delta_index = m_data.m_deltaVelocities.size();
    mb->setCompanionId(delta_index);
    m_data.m_deltaVelocities.resize(m_data.m_deltaVelocities.size() + ndof);
  }
  jac_index = m_data.m_jacobians.size();
  m_data.m_jacobians.resize(m_data.m_jacobians.size() + ndof);
  m_data.m_deltaVelocitiesUnitImpulse.resize(m_data.m_deltaVelocitiesUnitImpulse.size() + ndof);
  btScalar* jac = &m_data.m_jacobians[jac_index];
  mb->fillContactJacobianMultiDof(link, p_mb, n_mb, jac, m_data.scratch_r, m_data.scratch_v, m_data.scratch_m);
  btScalar* delta = &m_data.m_deltaVelocitiesUnitImpulse[jac_index];
  response_->update();
  response_->apply(jac, delta);

  // Both sides' Cartesian terms (Bullet's conventions; the fixed side's never act).
  const btVector3 rel_pos_fixed = p_fixed - fixed.getWorldTransform().getOrigin();
  const btVector3 zero(0, 0, 0);
  if (on_a) {
    row.m_relpos1CrossNormal = rel_pos.cross(normal);
    row.m_contactNormal1 = normal;
    row.m_relpos2CrossNormal = -rel_pos_fixed.cross(normal);
    row.m_contactNormal2 = -normal;
    row.m_angularComponentB = zero;
  } else {
    row.m_relpos1CrossNormal = rel_pos_fixed.cross(normal);
    row.m_contactNormal1 = normal;
    row.m_angularComponentA = zero;
    row.m_relpos2CrossNormal = -rel_pos.cross(normal);
    row.m_contactNormal2 = -normal;
  }

  double denom = 0.0, rel_vel = 0.0;
  const btScalar* v = mb->getVelocityVector();
  for (int i = 0; i < ndof; ++i) {
    denom += jac[i] * delta[i];
    rel_vel += v[i] * jac[i];
  }
  const double d = denom + cfm;
  row.m_jacDiagABInv = d > SIMD_EPSILON ? relaxation / d : 0.0;

  double distance = 0.0;
  if (!is_friction)
    distance = cp.getDistance() + info.m_linearSlop;
  else if (cp.m_contactPointFlags & BT_CONTACT_FLAG_FRICTION_ANCHOR)
    distance = (cp.getPositionWorldOnA() - cp.getPositionWorldOnB()).dot(normal);

  row.m_friction = cp.m_combinedFriction;
  double restitution = 0.0;
  if (!is_friction) {
    restitution = restitutionCurve(rel_vel, cp.m_combinedRestitution, info.m_restitutionVelocityThreshold);
    if (restitution <= 0.0) restitution = 0.0;
  }
  double positional_error = 0.0;
  double velocity_error = restitution - rel_vel;
  if (is_friction) {
    positional_error = -distance * erp / info.m_timeStep;
  } else if (distance > 0) {
    velocity_error -= distance / info.m_timeStep;  // speculative: close the gap within the step
  } else {
    positional_error = -distance * erp / info.m_timeStep;
  }
  row.m_rhs = (positional_error + velocity_error) * row.m_jacDiagABInv;
  row.m_rhsPenetration = 0.0;
  if (!is_friction) {
    row.m_lowerLimit = 0;
    row.m_upperLimit = 1e10f;
  } else {
    row.m_lowerLimit = -row.m_friction;
    row.m_upperLimit = row.m_friction;
  }
  row.m_cfm = cfm * row.m_jacDiagABInv;

  if (info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING) {
    if (std::abs(cp.m_prevRHS) > 1e-5 && cp.m_prevRHS < 2 * row.m_rhs && row.m_rhs < 2 * cp.m_prevRHS) {
      row.m_appliedImpulse =
          is_friction ? 0 : cp.m_appliedImpulse / cp.m_prevRHS * row.m_rhs * info.m_articulatedWarmstartingFactor;
      if (row.m_appliedImpulse < 0) row.m_appliedImpulse = 0;
    } else {
      row.m_appliedImpulse = 0.0;
    }
    if (row.m_appliedImpulse != 0.0) {
      const double impulse = row.m_appliedImpulse;
      mb->applyDeltaVeeMultiDof2(delta, impulse);
      applyDeltaVee(delta, impulse, delta_index, ndof);
    }
  } else {
    row.m_appliedImpulse = 0.0;
    row.m_appliedPushImpulse = 0.0;
  }
}

void SharedResponseSolver::createNonContactRows(const btContactSolverInfo& info) {
  // As Bullet: every multibody constraint of the group adds its rows (servos and limits use the
  // shared response themselves, servo_constraint.hpp), then optional articulated warm starting.
  for (int i = 0; i < m_tmpNumMultiBodyConstraints; ++i) {
    m_data.m_solverBodyPool = &m_tmpSolverBodyPool;
    m_data.m_fixedBodyId = m_fixedBodyId;
    m_tmpMultiBodyConstraints[i]->createConstraintRows(m_multiBodyNonContactConstraints, m_data, info);
  }
  for (int i = 0; i < m_multiBodyNonContactConstraints.size(); ++i) {
    btMultiBodySolverConstraint& row = m_multiBodyNonContactConstraints[i];
    if (!(info.m_solverMode & SOLVER_USE_ARTICULATED_WARMSTARTING)) {
      row.m_appliedImpulse = 0;
      continue;
    }
    row.m_appliedImpulse = row.m_orgConstraint->getAppliedImpulse(row.m_orgDofIndex) * info.m_articulatedWarmstartingFactor;
    if (row.m_appliedImpulse == 0.0) continue;
    const double impulse = row.m_appliedImpulse;
    if (btMultiBody* a = row.m_multiBodyA) {
      btScalar* dv = &m_data.m_deltaVelocitiesUnitImpulse[row.m_jacAindex];
      a->applyDeltaVeeMultiDof2(dv, impulse);
      applyDeltaVee(dv, impulse, row.m_deltaVelAindex, a->getNumDofs() + 6);
    }
    if (btMultiBody* b = row.m_multiBodyB) {
      btScalar* dv = &m_data.m_deltaVelocitiesUnitImpulse[row.m_jacBindex];
      b->applyDeltaVeeMultiDof2(dv, impulse);
      applyDeltaVee(dv, impulse, row.m_deltaVelBindex, b->getNumDofs() + 6);
    }
  }
}

void SharedResponseSolver::verifyResponses() {
  if (response_ == nullptr) return;
  btMultiBody* mb = response_->body();
  const int ndof = mb->getNumDofs() + 6;
  verify_delta_.resize(ndof);
  const auto check = [&](const btMultiBodyConstraintArray& rows) {
    for (int r = 0; r < rows.size(); ++r) {
      const btMultiBodySolverConstraint& c = rows[r];
      for (int side = 0; side < 2; ++side) {
        if ((side == 0 ? c.m_multiBodyA : c.m_multiBodyB) != mb) continue;
        const int index = side == 0 ? c.m_jacAindex : c.m_jacBindex;
        mb->calcAccelerationDeltasMultiDof(&m_data.m_jacobians[index], &verify_delta_[0], m_data.scratch_r,
                                           m_data.scratch_v);
        double scale = 0.0, error = 0.0;
        for (int i = 0; i < ndof; ++i) {
          scale = std::max(scale, std::abs(double(verify_delta_[i])));
          error = std::max(error, std::abs(m_data.m_deltaVelocitiesUnitImpulse[index + i] - verify_delta_[i]));
        }
        if (scale > 0.0) max_response_error_ = std::max(max_response_error_, error / scale);
        ++verified_rows_;
      }
    }
  };
  check(m_multiBodyNormalContactConstraints);
  check(m_multiBodyFrictionContactConstraints);
  check(m_multiBodyNonContactConstraints);
}

}  // namespace walk::sim

namespace walk::sim {

namespace {

// v += d s and w += d s, element by element (a product, then a sum, as Bullet's loops: packed or
// not, AVX or SSE2, every element is rounded the same). An AVX2 copy is picked at load time on
// CPUs that have it; the binaries stay portable.
#if defined(__GNUC__) && !defined(__clang__) && defined(__x86_64__)
__attribute__((target_clones("avx2", "default")))
#endif
void addScaledTwice(const double* __restrict d, double s, double* __restrict v, double* __restrict w, int n) {
  for (int i = 0; i < n; ++i) {
    const double dv = d[i] * s;
    v[i] += dv;
    w[i] += dv;
  }
}

}  // namespace

btScalar SharedResponseSolver::solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies,
                                                            btPersistentManifold** manifolds, int num_manifolds,
                                                            btTypedConstraint** constraints, int num_constraints,
                                                            const btContactSolverInfo& info,
                                                            btIDebugDraw* debug_drawer) {
  const btScalar out = btMultiBodyConstraintSolver::solveGroupCacheFriendlySetup(
      bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug_drawer);
  // Every row of the group exists now, with its final Jacobian.
  nz_.clear();
  listEntries(m_multiBodyNonContactConstraints, non_contact_entries_);
  listEntries(m_multiBodyNormalContactConstraints, normal_entries_);
  listEntries(m_multiBodyFrictionContactConstraints, friction_entries_);
  return out;
}

void SharedResponseSolver::listEntries(const btMultiBodyConstraintArray& rows, std::vector<RowEntries>& out) {
  out.resize(rows.size());
  const auto list = [&](const btMultiBody* mb, int jac_index, int& begin, int& count) {
    begin = static_cast<int>(nz_.size());
    count = 0;
    if (mb == nullptr) return;
    const int ndof = mb->getNumDofs() + 6;
    const btScalar* jac = &m_data.m_jacobians[jac_index];
    for (int i = 0; i < ndof; ++i)
      if (jac[i] != 0.0) {
        nz_.push_back(i);
        ++count;
      }
  };
  for (int r = 0; r < rows.size(); ++r) {
    const btMultiBodySolverConstraint& c = rows[r];
    list(c.m_multiBodyA, c.m_jacAindex, out[r].a_begin, out[r].a_count);
    list(c.m_multiBodyB, c.m_jacBindex, out[r].b_begin, out[r].b_count);
  }
}

void SharedResponseSolver::rowVelocity(const btMultiBodySolverConstraint& c, const RowEntries& e, double& dot_a,
                                       double& dot_b, btSolverBody*& body_a, btSolverBody*& body_b) {
  // J dv of the row, each side as Bullet's resolveSingleConstraintRowGeneric sums it, in the same
  // order, leaving out the products with the Jacobian's exact zeros.
  dot_a = 0.0;
  dot_b = 0.0;
  body_a = nullptr;
  body_b = nullptr;
  const int* nz = nz_.data();
  if (c.m_multiBodyA != nullptr) {
    const btScalar* jac = &m_data.m_jacobians[c.m_jacAindex];
    const btScalar* dv = &m_data.m_deltaVelocities[c.m_deltaVelAindex];
    for (int k = e.a_begin; k < e.a_begin + e.a_count; ++k) dot_a += jac[nz[k]] * dv[nz[k]];
  } else if (c.m_solverBodyIdA >= 0) {
    body_a = &m_tmpSolverBodyPool[c.m_solverBodyIdA];
    dot_a += c.m_contactNormal1.dot(body_a->internalGetDeltaLinearVelocity()) +
             c.m_relpos1CrossNormal.dot(body_a->internalGetDeltaAngularVelocity());
  }
  if (c.m_multiBodyB != nullptr) {
    const btScalar* jac = &m_data.m_jacobians[c.m_jacBindex];
    const btScalar* dv = &m_data.m_deltaVelocities[c.m_deltaVelBindex];
    for (int k = e.b_begin; k < e.b_begin + e.b_count; ++k) dot_b += jac[nz[k]] * dv[nz[k]];
  } else if (c.m_solverBodyIdB >= 0) {
    body_b = &m_tmpSolverBodyPool[c.m_solverBodyIdB];
    dot_b += c.m_contactNormal2.dot(body_b->internalGetDeltaLinearVelocity()) +
             c.m_relpos2CrossNormal.dot(body_b->internalGetDeltaAngularVelocity());
  }
}

void SharedResponseSolver::applyRowImpulse(const btMultiBodySolverConstraint& c, double delta_impulse,
                                           btSolverBody* body_a, btSolverBody* body_b) {
  // Bullet's applyDeltaVee on the solver's delta velocities and, as Bullet 3.24 is built
  // (DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS), btMultiBody::applyDeltaVeeMultiDof2 on
  // the multibody's own: the same products, element by element, in one pass.
  const auto axpy = [&](btMultiBody* mb, int unit_index, int velocity_index) {
    const int ndof = mb->getNumDofs() + 6;
    const btScalar* __restrict d = &m_data.m_deltaVelocitiesUnitImpulse[unit_index];
    btScalar* __restrict v = &m_data.m_deltaVelocities[velocity_index];
#ifdef DIRECTLY_UPDATE_VELOCITY_DURING_SOLVER_ITERATIONS
    // applyDeltaVeeMultiDof2's own buffer (m_deltaV, exposed read-only by Bullet).
    addScaledTwice(d, delta_impulse, v, const_cast<btScalar*>(mb->getDeltaVelocityVector()), ndof);
#else
    for (int i = 0; i < ndof; ++i) v[i] += d[i] * delta_impulse;
#endif
  };
  if (c.m_multiBodyA != nullptr)
    axpy(c.m_multiBodyA, c.m_jacAindex, c.m_deltaVelAindex);
  else if (c.m_solverBodyIdA >= 0)
    body_a->internalApplyImpulse(c.m_contactNormal1 * body_a->internalGetInvMass(), c.m_angularComponentA, delta_impulse);
  if (c.m_multiBodyB != nullptr)
    axpy(c.m_multiBodyB, c.m_jacBindex, c.m_deltaVelBindex);
  else if (c.m_solverBodyIdB >= 0)
    body_b->internalApplyImpulse(c.m_contactNormal2 * body_b->internalGetInvMass(), c.m_angularComponentB, delta_impulse);
}

double SharedResponseSolver::resolveRow(const btMultiBodySolverConstraint& c, const RowEntries& e) {
  double delta_impulse = c.m_rhs - double(c.m_appliedImpulse) * c.m_cfm;
  btSolverBody *body_a, *body_b;
  double dot_a, dot_b;
  rowVelocity(c, e, dot_a, dot_b, body_a, body_b);
  delta_impulse -= dot_a * c.m_jacDiagABInv;  // the two sides one after the other, as Bullet
  delta_impulse -= dot_b * c.m_jacDiagABInv;
  const double sum = double(c.m_appliedImpulse) + delta_impulse;
  if (sum < c.m_lowerLimit) {
    delta_impulse = c.m_lowerLimit - c.m_appliedImpulse;
    c.m_appliedImpulse = c.m_lowerLimit;
  } else if (sum > c.m_upperLimit) {
    delta_impulse = c.m_upperLimit - c.m_appliedImpulse;
    c.m_appliedImpulse = c.m_upperLimit;
  } else {
    c.m_appliedImpulse = sum;
  }
  applyRowImpulse(c, delta_impulse, body_a, body_b);
  return delta_impulse / c.m_jacDiagABInv;
}

double SharedResponseSolver::resolveConeRows(const btMultiBodySolverConstraint& c_a, const RowEntries& e_a,
                                             const btMultiBodySolverConstraint& c_b, const RowEntries& e_b) {
  // Bullet's resolveConeFrictionConstraintRows: both rows' unclamped impulses, then the pair
  // clipped to the friction circle of radius |lower limit|.
  btSolverBody *body_a, *body_b, *unused_a, *unused_b;
  double delta_b = c_b.m_rhs - double(c_b.m_appliedImpulse) * c_b.m_cfm;
  double dot_a, dot_b;
  rowVelocity(c_b, e_b, dot_a, dot_b, unused_a, unused_b);
  delta_b -= dot_a * c_b.m_jacDiagABInv;
  delta_b -= dot_b * c_b.m_jacDiagABInv;
  const double sum_b = double(c_b.m_appliedImpulse) + delta_b;
  double delta_a = c_a.m_rhs - double(c_a.m_appliedImpulse) * c_a.m_cfm;
  rowVelocity(c_a, e_a, dot_a, dot_b, body_a, body_b);
  delta_a -= dot_a * c_a.m_jacDiagABInv;
  delta_a -= dot_b * c_a.m_jacDiagABInv;
  const double sum_a = double(c_a.m_appliedImpulse) + delta_a;
  if (sum_a * sum_a + sum_b * sum_b >= c_a.m_lowerLimit * c_b.m_lowerLimit) {
    const double angle = btAtan2(sum_a, sum_b);
    const double clip_a = btFabs(c_a.m_lowerLimit * btSin(angle));
    const double clip_b = btFabs(c_b.m_lowerLimit * btCos(angle));
    if (sum_a < -clip_a) {
      delta_a = -clip_a - c_a.m_appliedImpulse;
      c_a.m_appliedImpulse = -clip_a;
    } else if (sum_a > clip_a) {
      delta_a = clip_a - c_a.m_appliedImpulse;
      c_a.m_appliedImpulse = clip_a;
    } else {
      c_a.m_appliedImpulse = sum_a;
    }
    if (sum_b < -clip_b) {
      delta_b = -clip_b - c_b.m_appliedImpulse;
      c_b.m_appliedImpulse = -clip_b;
    } else if (sum_b > clip_b) {
      delta_b = clip_b - c_b.m_appliedImpulse;
      c_b.m_appliedImpulse = clip_b;
    } else {
      c_b.m_appliedImpulse = sum_b;
    }
  } else {
    c_a.m_appliedImpulse = sum_a;
    c_b.m_appliedImpulse = sum_b;
  }
  // Bullet applies both with the solver bodies found for the rows; a friction pair shares its
  // two sides (one contact point), so the bodies of row a serve both.
  applyRowImpulse(c_a, delta_a, body_a, body_b);
  applyRowImpulse(c_b, delta_b, body_a, body_b);
  return delta_a / c_a.m_jacDiagABInv + delta_b / c_b.m_jacDiagABInv;
}

btScalar SharedResponseSolver::solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                                    btPersistentManifold** manifolds, int num_manifolds,
                                                    btTypedConstraint** constraints, int num_constraints,
                                                    const btContactSolverInfo& info, btIDebugDraw* debug_drawer) {
  if (m_multiBodySpinningFrictionContactConstraints.size() > 0 || m_multiBodyTorsionalFrictionContactConstraints.size() > 0)
    return btMultiBodyConstraintSolver::solveSingleIteration(iteration, bodies, num_bodies, manifolds, num_manifolds,
                                                             constraints, num_constraints, info, debug_drawer);
  double residual = btSequentialImpulseConstraintSolver::solveSingleIteration(
      iteration, bodies, num_bodies, manifolds, num_manifolds, constraints, num_constraints, info, debug_drawer);
  const auto pos_updated = [](const btMultiBodySolverConstraint& c) {
    if (c.m_multiBodyA) c.m_multiBodyA->setPosUpdated(false);
    if (c.m_multiBodyB) c.m_multiBodyB->setPosUpdated(false);
  };
  // Non-contact rows (servos, limits), alternating direction per iteration.
  double non_contact = 0.0;
  const int n_nc = m_multiBodyNonContactConstraints.size();
  for (int inner = 0; inner < info.m_numNonContactInnerIterations; ++inner) {
    non_contact = 0.0;
    for (int j = 0; j < n_nc; ++j) {
      const int index = (iteration & 1) ? j : n_nc - 1 - j;
      const btMultiBodySolverConstraint& c = m_multiBodyNonContactConstraints[index];
      const double r = resolveRow(c, non_contact_entries_[index]);
      non_contact = btMax(non_contact, r * r);
      pos_updated(c);
    }
  }
  residual = btMax(residual, non_contact);
  // Normal contact rows.
  for (int j = 0; j < m_multiBodyNormalContactConstraints.size(); ++j) {
    const btMultiBodySolverConstraint& c = m_multiBodyNormalContactConstraints[j];
    double r = 0.0;
    if (iteration < info.m_numIterations) r = resolveRow(c, normal_entries_[j]);
    residual = btMax(residual, r * r);
    pos_updated(c);
  }
  // Friction rows.
  const int n_f = m_multiBodyFrictionContactConstraints.size();
  if ((info.m_solverMode & SOLVER_USE_2_FRICTION_DIRECTIONS) && (info.m_solverMode & SOLVER_DISABLE_IMPLICIT_CONE_FRICTION) == 0) {
    for (int j = 0; j < n_f; ++j) {
      if (iteration >= info.m_numIterations) continue;
      btMultiBodySolverConstraint& c = m_multiBodyFrictionContactConstraints[j];
      const double total = m_multiBodyNormalContactConstraints[c.m_frictionIndex].m_appliedImpulse;
      ++j;
      btMultiBodySolverConstraint& c_b = m_multiBodyFrictionContactConstraints[j];
      if (c.m_frictionIndex != c_b.m_frictionIndex) continue;
      c.m_lowerLimit = -(c.m_friction * total);
      c.m_upperLimit = c.m_friction * total;
      c_b.m_lowerLimit = -(c_b.m_friction * total);
      c_b.m_upperLimit = c_b.m_friction * total;
      const double r = resolveConeRows(c, friction_entries_[j - 1], c_b, friction_entries_[j]);
      residual = btMax(residual, r * r);
      pos_updated(c_b);
      pos_updated(c);
    }
  } else {
    for (int j = 0; j < n_f; ++j) {
      if (iteration >= info.m_numIterations) continue;
      btMultiBodySolverConstraint& c = m_multiBodyFrictionContactConstraints[j];
      const double total = m_multiBodyNormalContactConstraints[c.m_frictionIndex].m_appliedImpulse;
      if (!(total > 0.0)) continue;
      c.m_lowerLimit = -(c.m_friction * total);
      c.m_upperLimit = c.m_friction * total;
      const double r = resolveRow(c, friction_entries_[j]);
      residual = btMax(residual, r * r);
      pos_updated(c);
    }
  }
  return residual;
}

}  // namespace walk::sim
