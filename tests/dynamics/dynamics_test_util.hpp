#pragma once
// Shared helpers of the dynamics tests: robots to run on, random states, Bullet forward dynamics.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "test_models.hpp"
#include "walk/dynamics/newton_euler.hpp"
#include "walk/model/model.hpp"
#include "walk/sim/multibody_builder.hpp"

namespace walk::test {

struct NamedModel {
  std::string name;
  Model model;
};

// The humanoids every dynamics test runs on: the test biped and the shipped robots small (24 DOF)
// and adult (50 DOF), loaded from their URDF files.
std::vector<NamedModel> dynamicsRobots();

// The model with every body's inertia turned by a random rotation (so it is not diagonal in the
// body frame), finalized again.
Model withRotatedInertias(Model model, std::mt19937& rng);

Eigen::VectorXd randomVector(std::mt19937& rng, int n, double scale);
Pose randomPose(std::mt19937& rng);

// Bullet's forward dynamics (Featherstone ABA) of `mb` in its current state, with joint torques
// tau (model order, size nq) and gravity g_W applied to every body as m g at its COM; the
// floating base additionally gets gravity. Returns the joint accelerations in model order and,
// for a floating base, the base angular acceleration and COM acceleration (world).
struct BulletAccelerations {
  Eigen::VectorXd q_ddot;
  Eigen::Vector3d base_alpha_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d base_a_WCom = Eigen::Vector3d::Zero();
};
BulletAccelerations bulletForwardDynamics(const Model& model, sim::MultiBodyModel& mb, const Eigen::VectorXd& tau,
                                          const Eigen::Vector3d& g_W);

// max |a - b| / max(|b|_inf, 1e-300).
double maxRelativeError(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace walk::test
