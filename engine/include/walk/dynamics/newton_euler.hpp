#pragma once
// Recursive Newton-Euler inverse dynamics (2-19..2-28) in world coordinates, with the stance
// ankle as the first joint (2.4.2): the stance foot is the fixed base, the stance leg is traversed
// from the ankle up to the pelvis, then the rest of the tree.
//
// Outputs
//  - tau (nq): tau_j is the torque the motor of joint j applies to the joint's child body (the
//    body the model attaches the joint to) about +axis; the parent receives -tau_j.
//  - ground wrench: the force f_W and the moment n_W that the ground exerts on the stance foot,
//    in world axes, the moment taken about the stance sole frame origin p_WS.
//
// Every traversal (left stance, right stance, model root) is built once in NewtonEulerData's
// constructor; a pass allocates nothing.
#include <array>
#include <vector>

#include <Eigen/Core>

#include "walk/dynamics/rerooted_tree.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/model/model.hpp"

namespace walk {

inline constexpr double kGravity_m_s2 = 9.81;

// Wrench the environment exerts on the fixed base body.
struct GroundWrench {
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();  // force [N], world axes
  Eigen::Vector3d n_W = Eigen::Vector3d::Zero();  // moment [N m] about p_W, world axes
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // point the moment is taken about (sole origin)
};

struct NewtonEulerData {
  explicit NewtonEulerData(const Model& model);

  // Gravity acceleration in world [m/s^2].
  Eigen::Vector3d g_W{0.0, 0.0, -kGravity_m_s2};

  // Precomputed traversals: trees[index(Side)] re-rooted at that foot (models with legs only),
  // root_tree at the model root.
  std::array<ReRootedTree, 2> trees;
  ReRootedTree root_tree;

  // Results of the last pass (indexed by body).
  Eigen::VectorXd tau;                   // joint torques (nq) [N m]
  GroundWrench ground;                   // wrench on the fixed base
  std::vector<Eigen::Vector3d> w_W;      // angular velocity (2-19, 2-23)
  std::vector<Eigen::Vector3d> alpha_W;  // angular acceleration (2-21, 2-25)
  std::vector<Eigen::Vector3d> a_WBcom;  // COM linear acceleration (2-26)

  // Scratch (indexed by slot).
  std::vector<Eigen::Vector3d> a_WO;     // acceleration of the slot's pivot point (2-22)
  std::vector<Eigen::Vector3d> f_W;      // force exerted on the slot by its parent (2-27)
  std::vector<Eigen::Vector3d> n_WO;     // moment on the slot by its parent, about its pivot (2-28)
};

// Inverse dynamics with the sole of `stance` fixed in world (its foot at rest). `kin` holds the
// poses at the current q, e.g. from forwardKinematicsFixedFoot(model, q, stance, X_WS, kin).
// q_dot, q_ddot: size nq. Results in data.tau and data.ground (moment about the stance sole origin).
// Throws std::invalid_argument when the model has no legs or a vector has the wrong size.
void newtonEulerFixedFoot(const Model& model, const KinematicsData& kin, const Eigen::Ref<const Eigen::VectorXd>& q_dot,
                          const Eigen::Ref<const Eigen::VectorXd>& q_ddot, Side stance, NewtonEulerData& data);

// The same with the model root (body 0) fixed in world at kin.X_WB[0]; the reaction wrench is
// taken about the root origin. For trees without legs (tests of the recursion itself).
void newtonEulerFixedRoot(const Model& model, const KinematicsData& kin, const Eigen::Ref<const Eigen::VectorXd>& q_dot,
                          const Eigen::Ref<const Eigen::VectorXd>& q_ddot, NewtonEulerData& data);

// The pass on an arbitrary precomputed traversal with its base at rest; the moment of the base
// reaction is taken about p_WBase.
void newtonEuler(const Model& model, const ReRootedTree& tree, const KinematicsData& kin,
                 const Eigen::Ref<const Eigen::VectorXd>& q_dot, const Eigen::Ref<const Eigen::VectorXd>& q_ddot,
                 const Eigen::Vector3d& p_WBase, NewtonEulerData& data);

}  // namespace walk
