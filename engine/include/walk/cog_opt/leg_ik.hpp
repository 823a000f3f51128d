#pragma once
// The IK of the COG-height optimisation: the twelve leg joints solve the twelve rows of (3-39)
// without the arm and momentum rows - stance-foot orientation (3, the pelvis attitude), swing-foot
// pose (6) and COG (3) - on the F-Jacobian (stance sole held), by Newton steps on the square
// system J_legs dtheta = e. The upper body is held at a fixed posture.
//
// Why square: with 12 equations in 12 unknowns the solution is locally unique, a function of the
// sample's targets only (no warm-start path dependence in a null space), and its derivative is
// exactly the pseudoinverse of (5-11), here the inverse: dtheta/dC = J_legs^-1 E_cog. The
// derivative tests against finite differences of the whole pipeline depend on that.
// Sized at construction; solve() does not allocate on success.
#include <array>
#include <string>

#include <Eigen/Core>
#include <Eigen/LU>

#include "walk/ik/ik_types.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/global_jacobian.hpp"

namespace walk::cog_opt {

inline constexpr int kLegDofs = 12;
using LegMatrix = Eigen::Matrix<double, kLegDofs, kLegDofs>;
using LegVector = Eigen::Matrix<double, kLegDofs, 1>;

// Targets of one sample (world frame W).
struct LegIkTargets {
  Eigen::Matrix3d R_PelvisStanceSole = Eigen::Matrix3d::Identity();  // R_RF of the ChainOrientation task
  Pose X_WSwingSole;
  Eigen::Vector3d p_WCog = Eigen::Vector3d::Zero();
};

class LegIk {
 public:
  explicit LegIk(const Model& model);

  // Newton from q (in: start; out: solution; only leg entries change) until every task error
  // is below tolerance (m, rad). Returns false with message() set when it does not converge in
  // max_iterations, a leg joint leaves its limits, or J_legs is singular.
  bool solve(Side stance, const Pose& X_WS, const LegIkTargets& targets, Eigen::Ref<Eigen::VectorXd> q,
             int max_iterations, double tolerance, double max_step_rad = 0.3);

  // At the solution: LU of J_legs (rows: stance orientation 0-2, swing pose 3-8, COG 9-11).
  const Eigen::PartialPivLU<LegMatrix>& factor() const { return lu_; }
  const KinematicsData& kinematics() const { return kin_; }
  int iterations() const { return iterations_; }
  const std::string& message() const { return message_; }
  // q index of leg joint j (0..5 left hip yaw..ankle roll, 6..11 right).
  const std::array<int, kLegDofs>& legQ() const { return leg_q_; }

 private:
  void evaluate(Side stance, const Pose& X_WS, const LegIkTargets& targets, const Eigen::Ref<const Eigen::VectorXd>& q);

  const Model* model_;
  TaskSet tasks_;
  std::array<int, kLegDofs> leg_q_{};
  KinematicsData kin_;
  GlobalJacobianWorkspace ws_;
  Eigen::MatrixXd J_;
  Eigen::VectorXd e_, dq_sample_;
  LegMatrix J_legs_;
  LegVector e_legs_;
  Eigen::PartialPivLU<LegMatrix> lu_;
  std::array<ik::IkTaskTarget, 3> targets_;
  int iterations_ = 0;
  std::string message_;
};

}  // namespace walk::cog_opt
