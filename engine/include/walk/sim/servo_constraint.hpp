#pragma once
// One joint's motor servo as a row of Bullet's constraint solver.
//
// Servo row. Its PD law is evaluated at the end-of-step velocity (implicit in velocity,
// unconditionally stable) instead of the start of the step (explicit, stable only while kd dt / I
// and sqrt(kp / I) dt stay small, which the light distal links - 20 g fingers, the small robot's
// feet - and the damping of the adult's stance sway both violate at 1 kHz). The servo torque of
// the step, with q+ = q + dt qd+ (Bullet's semi-implicit Euler),
//     tau = kp (q_t - q+) + kd (qd_t - qd+) + tau_ff = C (v_ref - qd+),
//     C = kp dt + kd,   v_ref = (kp (q_t - q) + kd qd_t + tau_ff) / C,
// is a damper towards v_ref: a soft velocity constraint on the joint with impulse
//     lambda = (v_ref - qd_free) / (1 / m_eff + 1 / (C dt)),   |lambda| <= effort_max dt,
// where qd_free is the velocity without the servo and m_eff = 1 / (M^-1)_jj. Bullet's solver
// takes the softness as its CFM term. (This is the "stable PD" of Tan, Liu and Turk, 2011, in
// its velocity-implicit form.)
//
// The Jacobian is the unit vector of the joint coordinate on one multibody: the generalized
// impulse e_j acts on the joint's child and, through the articulated dynamics, its parent.
#include <BulletDynamics/Featherstone/btMultiBodyConstraint.h>

#include "walk/sim/multibody_response.hpp"

namespace walk::sim {

class ServoConstraint final : public btMultiBodyConstraint {
 public:
  ServoConstraint(btMultiBody* body, int link);

  // For the next step: the servo's reference velocity v_ref [rad/s], its damping C [N m s/rad]
  // (C = 0 switches the servo off) and the torque bound [N m].
  void setTarget(double v_ref_rad_s, double damping_Nms, double effort_max_Nm);
  // Torque the servo applied in the last solved step [N m].
  double servoTorque(double dt_s) { return getAppliedImpulse(0) / dt_s; }
  // Largest joint velocity change the servo row can cause in the current step (set when its row
  // is built; joint_limit_constraint.hpp uses it) [rad/s].
  double maxVelocityChange() const { return max_dv_; }
  // With a response (the world's, WorldParams::shared_mass_matrix_rows) the row's velocity
  // response is a column of the step's shared M^-1 instead of one articulated-body pass; null =
  // Bullet's fillMultiBodyConstraint. The response must outlive this constraint.
  void setSharedResponse(MultiBodyResponse* response) { response_ = response; }

  void finalizeMultiDof() override;
  int getIslandIdA() const override;
  int getIslandIdB() const override;
  void createConstraintRows(btMultiBodyConstraintArray& rows, btMultiBodyJacobianData& data,
                            const btContactSolverInfo& info) override;
  void debugDraw(class btIDebugDraw*) override {}

 private:
  mutable const btCollisionObject* island_collider_ = nullptr;  // jointIslandCollider, found once
  MultiBodyResponse* response_ = nullptr;
  double max_dv_ = 0.0;
  double v_ref_ = 0.0;
  double damping_ = 0.0;
  double effort_max_ = 0.0;
};

}  // namespace walk::sim
