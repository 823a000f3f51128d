#pragma once
// Bullet's multibody constraint solver with the contact rows of one multibody (the robot) built
// from the step's shared MultiBodyResponse (M^-1 J^T with J the contact Jacobian) instead of one
// articulated-body pass (btMultiBody::calcAccelerationDeltasMultiDof) per row. Everything else is
// Bullet's: the solver iterations, the write-back, and the rules of a contact row
// (btMultiBodyConstraintSolver::convertMultiBodyContact / setupMultiBodyContactConstraint of
// Bullet 3.24, followed here): ERP (m_erp2) and CFM of the point or the solver info, restitution
// curve, linear slop, speculative distance, friction directions from btPlaneSpace1 (or the cached
// ones), anisotropic friction, friction index, and articulated warm starting when enabled.
//
// A manifold is built the fast way when one side is the registered multibody and the other side
// does not move in the solver (static or fixed terrain: no btRigidBody in the solver body) and no
// point has rolling or spinning friction; any other manifold (robot against a free box, two
// multibodies, rigid bodies only) goes through Bullet's own code, in the same order.
//
// The solver iterations are Bullet's (btMultiBodyConstraintSolver::solveSingleIteration of 3.24:
// the same rows, order, limits, cone friction and residual), with each row's J dv taken over the
// non-zero entries of its Jacobian only (listed once per step after the rows are built): a servo
// or limit row's Jacobian is one unit entry, a contact row's the base and the link's ancestors.
// The terms left out are exact zeros, so every sum, and so every step, is the same to the last
// bit. Rows of spinning or torsional friction (never built the fast way) take Bullet's own
// iteration.
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>

#include "walk/sim/multibody_response.hpp"

namespace walk::sim {

ATTRIBUTE_ALIGNED16(class) SharedResponseSolver : public btMultiBodyConstraintSolver {
 public:
  BT_DECLARE_ALIGNED_ALLOCATOR();

  // `response` (may be null: plain Bullet) must outlive the solver.
  explicit SharedResponseSolver(MultiBodyResponse* response = nullptr) { setResponse(response); }
  void setResponse(MultiBodyResponse* response);
  MultiBodyResponse* response() const { return response_; }

  // Tests: after building the rows of a step, recompute the velocity response of every row on the
  // registered multibody with Bullet's calcAccelerationDeltasMultiDof and keep the largest
  // relative difference max_k |d_shared - d_bullet|_k / max_k |d_bullet|_k (a slow path).
  void setVerifyResponses(bool on) { verify_ = on; }
  double maxResponseError() const { return max_response_error_; }
  long verifiedRows() const { return verified_rows_; }
  long sharedContactRows() const { return shared_contact_rows_; }  // rows built the fast way so far

  // The rows of the last solved group (tests compare them with Bullet's).
  const btMultiBodyConstraintArray& normalContactRows() const { return m_multiBodyNormalContactConstraints; }
  const btMultiBodyConstraintArray& frictionContactRows() const { return m_multiBodyFrictionContactConstraints; }
  const btMultiBodyConstraintArray& nonContactRows() const { return m_multiBodyNonContactConstraints; }
  const btMultiBodyJacobianData& jacobianData() const { return m_data; }

 protected:
  void convertContacts(btPersistentManifold** manifolds, int num_manifolds, const btContactSolverInfo& info) override;
  btScalar solveGroupCacheFriendlySetup(btCollisionObject** bodies, int num_bodies, btPersistentManifold** manifolds,
                                        int num_manifolds, btTypedConstraint** constraints, int num_constraints,
                                        const btContactSolverInfo& info, btIDebugDraw* debug_drawer) override;
  btScalar solveSingleIteration(int iteration, btCollisionObject** bodies, int num_bodies,
                                btPersistentManifold** manifolds, int num_manifolds, btTypedConstraint** constraints,
                                int num_constraints, const btContactSolverInfo& info,
                                btIDebugDraw* debug_drawer) override;

 private:
  bool sharedEligible(const btPersistentManifold& manifold);
  void convertSharedContact(btPersistentManifold& manifold, const btContactSolverInfo& info);
  btMultiBodySolverConstraint& addSharedRow(btMultiBodyConstraintArray& rows, btPersistentManifold& manifold,
                                            btManifoldPoint& cp, const btVector3& normal, bool is_friction,
                                            int friction_index, const btContactSolverInfo& info);
  void setupSharedRow(btMultiBodySolverConstraint& row, const btVector3& normal, btManifoldPoint& cp,
                      const btContactSolverInfo& info, bool is_friction);
  void createNonContactRows(const btContactSolverInfo& info);
  void verifyResponses();

  // The non-zero Jacobian entries of one row, per multibody side: nz_[begin, begin + count).
  struct RowEntries {
    int a_begin = 0, a_count = 0, b_begin = 0, b_count = 0;
  };
  void listEntries(const btMultiBodyConstraintArray& rows, std::vector<RowEntries>& out);
  void rowVelocity(const btMultiBodySolverConstraint& c, const RowEntries& e, double& dot_a, double& dot_b,
                   btSolverBody*& body_a, btSolverBody*& body_b);
  void applyRowImpulse(const btMultiBodySolverConstraint& c, double delta_impulse, btSolverBody* body_a,
                       btSolverBody* body_b);
  double resolveRow(const btMultiBodySolverConstraint& c, const RowEntries& e);
  double resolveConeRows(const btMultiBodySolverConstraint& c_a, const RowEntries& e_a,
                         const btMultiBodySolverConstraint& c_b, const RowEntries& e_b);

  MultiBodyResponse* response_ = nullptr;
  bool verify_ = false;
  double max_response_error_ = 0.0;
  long verified_rows_ = 0;
  long shared_contact_rows_ = 0;
  btAlignedObjectArray<btScalar> verify_delta_;
  // Filled per step after the rows are built; they keep their capacity, so no allocation once
  // the largest step has been seen.
  std::vector<int> nz_;
  std::vector<RowEntries> non_contact_entries_, normal_entries_, friction_entries_;
};

}  // namespace walk::sim
