#pragma once
// The velocity response of a btMultiBody to generalized impulses, shared by every solver row of a
// physics step: the inverse joint-space inertia M^-1 (Featherstone, "Rigid Body Dynamics
// Algorithms", ch. 6), computed once per step instead of one articulated-body pass
// (btMultiBody::calcAccelerationDeltasMultiDof) per row.
//
// Coordinates are Bullet's: u = [omega_W (3), v_WBaseCom (3), q_dot (n)], generalized forces
// [torque_W about the base COM, force_W, joint torques], the format of a row's Jacobian. The
// response of a row with Jacobian J is M^-1 J^T; a row on one joint coordinate (J = +-e_j) has the
// column +-M^-1 e_j. M depends on the configuration only: it is valid from Bullet's forward
// dynamics of a step until the positions are integrated at its end (invalidate() per step).
//
// Two ways to get M^-1 (MassMatrixMethod):
//   - CompositeRigidBody: M from the composite-rigid-body algorithm on the multibody's own link
//     data (masses, principal inertias, cached parent rotations and COM offsets, joint axes), its
//     branch-induced sparse factorisation M = L^T L (RBDA 6.5: L has the sparsity of the tree,
//     the base's 6 DOF a chain at its root), then M^-1 = L^-1 L^-T.
//   - BulletUnitImpulses: n + 6 articulated-body passes, one per unit generalized impulse (exactly
//     Bullet's own response, n + 6 passes per step instead of one per row).
// Nothing allocates after construction.
#include <vector>

#include <Eigen/Core>
#include <LinearMath/btAlignedObjectArray.h>
#include <LinearMath/btVector3.h>

class btMultiBody;

namespace walk::sim {

enum class MassMatrixMethod { CompositeRigidBody, BulletUnitImpulses };

class MultiBodyResponse {
 public:
  // Throws std::invalid_argument for a null multibody.
  explicit MultiBodyResponse(btMultiBody* body, MassMatrixMethod method = MassMatrixMethod::CompositeRigidBody);

  btMultiBody* body() const { return body_; }
  MassMatrixMethod method() const { return method_; }
  void setMethod(MassMatrixMethod method);
  int size() const { return n_; }  // 6 + number of DOFs

  // Marks M^-1 stale (the configuration changed). World::step calls this before every step.
  void invalidate() { valid_ = false; }
  // Computes M^-1 if stale. Call after Bullet's forward dynamics of the step (inside the solver).
  void update();
  bool valid() const { return valid_; }
  int updates() const { return updates_; }  // how often M^-1 was computed (tests, benchmarks)

  // M^-1 (valid after update()); base rows and columns are zero for a fixed base.
  const Eigen::MatrixXd& inverseMass() const { return m_inv_; }
  // The joint-space mass matrix of the last CompositeRigidBody update (tests).
  const Eigen::MatrixXd& massMatrix() const { return m_; }

  // response = M^-1 force (size() entries each), using only the non-zero entries of `force`.
  void apply(const double* force, double* response) const;
  // response = sign M^-1 e_k: the response of a row on generalized coordinate k.
  void applyUnit(int k, double sign, double* response) const;

 private:
  void compositeRigidBody();
  void bulletUnitImpulses();

  btMultiBody* body_;
  MassMatrixMethod method_;
  int n_;
  bool fixed_base_;
  bool valid_ = false;
  int updates_ = 0;
  Eigen::MatrixXd m_;      // joint-space mass matrix, n x n
  Eigen::MatrixXd m_inv_;  // its inverse
  void factoriseAndInvert();
  // DOF tree: parent_[k] < k is the DOF k depends on (-1 at the root; a fixed base has no base DOF).
  std::vector<int> parent_;
  int first_ = 0;              // first DOF in the factorisation: 0, or 6 for a fixed base
  Eigen::MatrixXd l_;          // L (lower triangle, tree sparsity), then L^-1 in the same storage
  // Per body (0 = base, b = link + 1): composite spatial inertia and parent-to-body transform.
  std::vector<Eigen::Matrix<double, 6, 6>> ic_;
  std::vector<Eigen::Matrix<double, 6, 6>> x_;
  Eigen::VectorXd unit_, out_;
  btAlignedObjectArray<double> scratch_r_;
  btAlignedObjectArray<btVector3> scratch_v_;
};

}  // namespace walk::sim
