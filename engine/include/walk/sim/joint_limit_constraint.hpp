#pragma once
// One joint's position limits (the URDF limits) as unilateral rows of Bullet's constraint solver:
// q+ >= q_min and q+ <= q_max. A row is added when the joint could reach its limit within the step
// (speculative: a 20 g link reaches 40 rad/s in one step at full torque, so a row added only after
// the crossing - Bullet's btMultiBodyJointLimitConstraint - lets it overshoot); it removes the
// approach velocity that would cross and pushes a violation back at the rate erp / dt.
// The world adds every limit constraint after every servo constraint, so that the solver's last
// (forward) sweep ends with the limits.
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include "walk/sim/servo_constraint.hpp"

namespace walk::sim {

class JointLimitConstraint final : public btMultiBodyConstraint {
 public:
  // `servo` (may be null) is the same joint's servo row, whose reach this step widens the window.
  JointLimitConstraint(btMultiBody* body, int link, double q_min_rad, double q_max_rad, const ServoConstraint* servo);

  // Torque the limits applied in the last solved step (positive pushes towards +q) [N m].
  double limitTorque(double dt_s) { return (getAppliedImpulse(0) - getAppliedImpulse(1)) / dt_s; }
  // As ServoConstraint::setSharedResponse: rows respond through the step's shared M^-1 (null =
  // Bullet's fillMultiBodyConstraint). The response must outlive this constraint.
  void setSharedResponse(MultiBodyResponse* response) { response_ = response; }

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override { return getIslandIdA(); }
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(class btIDebugDraw*) override {}

 private:
  mutable const btCollisionObject* island_collider_ = nullptr;  // jointIslandCollider, found once
  void addRow(int row, double distance_rad, btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
              const btContactSolverInfo& info);
  double q_min_, q_max_;
  const ServoConstraint* servo_;
  MultiBodyResponse* response_ = nullptr;
};

}  // namespace walk::sim
