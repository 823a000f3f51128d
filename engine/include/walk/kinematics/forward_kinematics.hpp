#pragma once
// Forward kinematics of all bodies and frames, and the COG (3-12).
#include <vector>

#include <Eigen/Core>

#include "walk/model/model.hpp"

namespace walk {

// Scratch workspace for kinematics; sized once from the model, no allocation afterwards.
struct KinematicsData {
  explicit KinematicsData(const Model& model);

  std::vector<Pose> X_WB;               // pose of every body in world
  std::vector<Eigen::Vector3d> z_W;     // joint axis of body b in world (b >= 1)
  std::vector<Eigen::Vector3d> p_WBcom; // COM of every body in world
  Eigen::Vector3d p_WCog = Eigen::Vector3d::Zero();  // whole-robot centre of gravity (3-12)
};

// Forward kinematics from the root pose X_WR (pelvis in world) and joint positions q (size nq).
void forwardKinematics(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, const Pose& X_WR,
                       KinematicsData& data);

// Forward kinematics with the sole of `stance` placed at X_WS (the stance foot fixed in world):
// the root pose follows from q. This is the kinematics the F-Jacobian differentiates.
void forwardKinematicsFixedFoot(const Model& model, const Eigen::Ref<const Eigen::VectorXd>& q, Side stance,
                                const Pose& X_WS, KinematicsData& data);

// Pose of a model frame in world, from data filled by forwardKinematics*.
inline Pose framePose(const Model& model, const KinematicsData& data, int frame) {
  const Frame& f = model.frames[frame];
  return data.X_WB[f.body] * f.X_BF;
}

}  // namespace walk
