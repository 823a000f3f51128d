#pragma once
// Bullet btMultiBody built from a walk::Model (same masses, inertias, joint limits).
//
//  - buildFloatingBaseMultiBody: pelvis-rooted, free-floating base (for the simulated world).
//  - buildFixedFootMultiBody: re-rooted at the stance foot, which is the fixed base (the tree of
//    Newton-Euler with the stance ankle as first joint, 2.4.2); used to check the dynamics.
//  - buildFixedRootMultiBody: the model root fixed in world.
//
// Bullet puts each link frame at the link COM and needs a diagonal inertia there, so every link
// frame L is the body's COM with the body's principal axes: X_BL = (R_BL, p_BCom). A reversed
// joint (stance leg below the pelvis) gets the negated axis, so that every Bullet joint coordinate
// equals the model's q, its velocity q_dot and its joint torque the model's tau (torque on the
// model joint's child about +axis). Damping is zero, sleeping is off, the gyroscopic term is on.
#include <memory>
#include <string>
#include <vector>

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <Eigen/Core>

#include "walk/dynamics/rerooted_tree.hpp"
#include "walk/model/model.hpp"

static_assert(sizeof(btScalar) == 8, "walk_sim needs Bullet in double precision (bullet-float64)");

namespace walk::sim {

struct MultiBodyModel {
  std::unique_ptr<btMultiBody> multibody;
  ReRootedTree tree;                  // slot 0 = Bullet base, slot k = Bullet link k - 1
  bool fixed_base = false;
  std::vector<int> link_of_body;      // Bullet link of each model body; -1 for the base body
  std::vector<int> q_index_of_link;   // model configuration index driven by each Bullet link
  std::vector<Pose> X_BL;             // Bullet link frame (COM, principal axes) in each body frame
  std::vector<std::string> link_names, joint_names;  // storage for the names Bullet points to

  int numLinks() const { return multibody->getNumLinks(); }
};

MultiBodyModel buildFloatingBaseMultiBody(const Model& model);
MultiBodyModel buildFixedFootMultiBody(const Model& model, Side stance);
MultiBodyModel buildFixedRootMultiBody(const Model& model);
// General form: the tree re-rooted at tree.base_body, base fixed or floating.
MultiBodyModel buildMultiBody(const Model& model, const ReRootedTree& tree, bool fixed_base);

// Sets Bullet's joint positions and velocities from the model's q, q_dot (size nq) and updates
// the link caches. Throws std::invalid_argument on a size mismatch.
void setJointState(MultiBodyModel& mb, const Eigen::Ref<const Eigen::VectorXd>& q,
                   const Eigen::Ref<const Eigen::VectorXd>& q_dot);

// Places the Bullet base so that the base body's frame is at X_WBase (the base twist is not touched).
void setBasePose(MultiBodyModel& mb, const Pose& X_WBase);

// Pose in world of a model body's frame, from Bullet's current state (base pose + joint positions).
Pose bodyPose(const MultiBodyModel& mb, int body);

// Conversions.
btVector3 toBullet(const Eigen::Vector3d& v);
Eigen::Vector3d fromBullet(const btVector3& v);
btMatrix3x3 toBulletMatrix(const Eigen::Matrix3d& R);
Eigen::Matrix3d fromBulletMatrix(const btMatrix3x3& R);

}  // namespace walk::sim
