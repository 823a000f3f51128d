#pragma once
// Finite-difference references for the Jacobian tests (test-only helpers).
//
// A generalized coordinate is perturbed along direction j of the JacobianRoot's velocity:
//  - floating base: j < 3 moves the root origin in world, 3 <= j < 6 rotates the root on the left
//    (R = exp([t e_j]) R, a world-frame angular velocity), j >= 6 moves joint j - 6;
//  - F-form: joint j moves while the stance sole stays at X_WS (forwardKinematicsFixedFoot).
// Derivatives are central differences with step h; orientation derivatives are
// log(R(+h) R(-h)^T) / 2h (rotationError).
// Relative error of a Jacobian: max |J - J_fd| / max(max |J_fd|, 1e-3), i.e. relative to the
// max-abs-entry norm of the reference; the floor only matters for a Jacobian that is exactly
// zero (e.g. the chain rotation of a frame on the root), which is then held to 1e-9 absolute.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "test_models.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/jacobian_root.hpp"
#include "walk/model/pose.hpp"

namespace walk::test {

inline constexpr double kFdStep = 1e-6;
inline constexpr double kFdRelTol = 1e-6;

inline double relativeError(const Eigen::MatrixXd& J, const Eigen::MatrixXd& J_ref) {
  double ref = 1e-3, diff = 0.0;
  for (Eigen::Index c = 0; c < J.cols(); ++c)
    for (Eigen::Index r = 0; r < J.rows(); ++r) {
      ref = std::max(ref, std::abs(J_ref(r, c)));
      diff = std::max(diff, std::abs(J(r, c) - J_ref(r, c)));
    }
  return diff / ref;
}

// max |a - b| over all entries (a plain loop: GCC 12 warns falsely on Eigen's AVX-512 reductions).
inline double maxAbsDiff(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) {
  double d = 0.0;
  for (Eigen::Index c = 0; c < a.cols(); ++c)
    for (Eigen::Index r = 0; r < a.rows(); ++r) d = std::max(d, std::abs(a(r, c) - b(r, c)));
  return d;
}

inline Pose randomPose(std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Pose X;
  X.R = rpy(3.0 * u(rng), 1.5 * u(rng), 3.0 * u(rng));
  X.p = {0.5 * u(rng), 0.5 * u(rng), 0.5 * u(rng)};
  return X;
}

// One posture of one robot under one JacobianRoot, with FK at +-h along any direction.
class Posture {
 public:
  // X_anchor is the root pose (floating base) or the stance sole pose (F-form).
  Posture(const Model& model, const JacobianRoot& root, Eigen::VectorXd q, const Pose& X_anchor)
      : model_(model), root_(root), q_(std::move(q)), X_anchor_(X_anchor), kin(model), plus(model), minus(model) {
    eval(-1, 0.0, kin);
  }

  int nv() const { return root_.nv(model_); }

  // Kinematics after moving t along direction j (j = -1: the nominal posture).
  void eval(int j, double t, KinematicsData& out) const {
    Eigen::VectorXd q = q_;
    Pose X = X_anchor_;
    if (root_.isFixedFoot()) {
      if (j >= 0) q[j] += t;
      forwardKinematicsFixedFoot(model_, q, root_.stance, X, out);
      return;
    }
    if (j >= 0 && j < 3) X.p[j] += t;
    if (j >= 3 && j < 6) X.R = Eigen::AngleAxisd(t, Eigen::Vector3d::Unit(j - 3)).toRotationMatrix() * X.R;
    if (j >= 6) q[j - 6] += t;
    forwardKinematics(model_, q, X, out);
  }

  // Central-difference Jacobian of a vector quantity f(kin) (rows = f's size).
  Eigen::MatrixXd fdJacobian(const std::function<Eigen::VectorXd(const KinematicsData&)>& f) {
    Eigen::MatrixXd J;
    for (int j = 0; j < nv(); ++j) {
      eval(j, kFdStep, plus);
      eval(j, -kFdStep, minus);
      const Eigen::VectorXd d = (f(plus) - f(minus)) / (2.0 * kFdStep);
      if (j == 0) J.resize(d.size(), nv());
      J.col(j) = d;
    }
    return J;
  }

  // Central-difference angular-velocity Jacobian of a rotation R(kin) (3 x nv).
  Eigen::MatrixXd fdRotationJacobian(const std::function<Eigen::Matrix3d(const KinematicsData&)>& R) {
    Eigen::MatrixXd J(3, nv());
    for (int j = 0; j < nv(); ++j) {
      eval(j, kFdStep, plus);
      eval(j, -kFdStep, minus);
      J.block<3, 1>(0, j) = rotationError(R(plus), R(minus)) / (2.0 * kFdStep);
    }
    return J;
  }

  // Momentum of the motion along each direction with link velocities from central differences
  // of every link's COM position and orientation, summed as (2-29..2-34): rows [P; L_G].
  Eigen::MatrixXd fdMomentumJacobian() {
    Eigen::MatrixXd J(6, nv());
    const int n = static_cast<int>(model_.bodies.size());
    for (int j = 0; j < nv(); ++j) {
      eval(j, kFdStep, plus);
      eval(j, -kFdStep, minus);
      Eigen::Vector3d P = Eigen::Vector3d::Zero(), L = Eigen::Vector3d::Zero();
      for (int b = 0; b < n; ++b) {
        const Body& body = model_.bodies[b];
        const Eigen::Vector3d v_c = (plus.p_WBcom[b] - minus.p_WBcom[b]) / (2.0 * kFdStep);
        const Eigen::Vector3d w = rotationError(plus.X_WB[b].R, minus.X_WB[b].R) / (2.0 * kFdStep);
        const Eigen::Matrix3d& R = kin.X_WB[b].R;
        P += body.mass_kg * v_c;
        L += R * body.I_Com_B * R.transpose() * w + (kin.p_WBcom[b] - kin.p_WCog).cross(body.mass_kg * v_c);
      }
      J.block<3, 1>(0, j) = P;
      J.block<3, 1>(3, j) = L;
    }
    return J;
  }

  const Model& model() const { return model_; }
  const JacobianRoot& root() const { return root_; }

 private:
  const Model& model_;
  JacobianRoot root_;
  Eigen::VectorXd q_;
  Pose X_anchor_;

 public:
  KinematicsData kin;  // nominal posture

 private:
  KinematicsData plus, minus;
};

}  // namespace walk::test
