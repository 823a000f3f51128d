#pragma once
// One solver row on one joint coordinate of a multibody (Jacobian sign e_k, k = 6 + DOF offset),
// the row of a servo (servo_constraint.hpp) or a joint limit (joint_limit_constraint.hpp), filled
// with the same rules as btMultiBodyConstraint::fillMultiBodyConstraint (no second body, no
// position error, relaxation 1) but with its velocity response taken from the step's shared
// MultiBodyResponse (a column of M^-1) instead of an articulated-body pass.
//   effective mass 1 / (M^-1)_kk, rhs = (v_desired - sign qd_k) / (M^-1)_kk, cfm 0.
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include "walk/sim/multibody_response.hpp"

namespace walk::sim {

void fillJointCoordinateRow(btMultiBodySolverConstraint& row, btMultiBodyJacobianData& data, btMultiBody* body, int link,
                            const btScalar* jacobian, int k, double sign, const MultiBodyResponse& response,
                            double lower_limit, double upper_limit, double desired_velocity);

// The collider whose simulation island a joint row of `link` belongs to: the link's own, else the
// first link's that has one, else the base's (null if none). Bullet asks a constraint for its
// island many times per step (sorting the constraints); the rows keep this pointer and read the
// island tag, which changes, from it.
const btCollisionObject* jointIslandCollider(const btMultiBody& body, int link);

}  // namespace walk::sim
