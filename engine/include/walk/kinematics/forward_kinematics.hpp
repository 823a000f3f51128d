#pragma once
// Forward kinematics of all bodies and frames, the COG (3-12), and the accumulated mass and
// first moment of every subtree (3-21, 3-27) that the COG and momentum Jacobians use.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "walk/model/model.hpp"

namespace walk {

// Scratch workspace for kinematics; sized once from the model, no allocation afterwards.
// A KinematicsData belongs to the model it was constructed from (it caches per-joint facts).
struct KinematicsData {
  explicit KinematicsData(const Model& model);

  // Filled by forwardKinematics*:
  std::vector<Pose> X_WB;                // pose of every body in world
  std::vector<Pose> X_WF;                // pose of every model frame in world
  std::vector<Eigen::Vector3d> z_W;      // joint axis of body b in world (b >= 1); z_W[0] = 0
  std::vector<Eigen::Vector3d> p_WBcom;  // COM of every body in world
  // m_a r_a of (3-27): sum of m_k p_WBcom[k] over the subtree of b, in world [kg m].
  std::vector<Eigen::Vector3d> accumulated_first_moment_W;
  Eigen::Vector3d p_WCog = Eigen::Vector3d::Zero();  // whole-robot centre of gravity (3-12)

  // Constant, set by the constructor:
  std::vector<double> accumulated_mass_kg;  // m_a of (3-21): mass of the subtree of b [kg]
  // Per body: how its joint rotates (principal axis +-x/y/z or general) and whether X_PJ has
  // no rotation, so the forward pass can skip the general rotation products.
  std::vector<std::uint8_t> joint_axis_kind;
  std::vector<std::uint8_t> joint_origin_unrotated;
};

// Forward kinematics from the root pose X_WR (pelvis in world) and joint positions q (size nq).
// Throws std::invalid_argument when q or data does not match the model.
void forwardKinematics(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, const Pose& X_WR,
                       KinematicsData& data);

// Forward kinematics with the sole of `stance` placed at X_WS (the stance foot fixed in world):
// the root pose follows from q. This is the kinematics the F-Jacobian differentiates.
void forwardKinematicsFixedFoot(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, Side stance,
                                const Pose& X_WS, KinematicsData& data);

// Pose of a model frame in world, from data filled by forwardKinematics* (same as data.X_WF[frame]).
inline Pose framePose(const Model& model, const KinematicsData& data, int frame) {
  const Frame& f = model.frames[frame];
  return data.X_WB[f.body] * f.X_BF;
}

}  // namespace walk
