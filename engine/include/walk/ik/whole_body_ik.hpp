#pragma once
// Whole-body inverse kinematics of one sample on the global Jacobian (3-38)/(3-39), section 3.6,
// with RDLS, WLN or RWLN (section 2.3), or the conventional block-diagonal Jacobian (3-1).
//
// Each iteration, at the current q with the stance sole held at X_WS:
//   1. forward kinematics (stance foot fixed), the Jacobian J (tasks.rows() x nq) and the task
//      errors e (task_error.hpp); stop when every task is within its tolerance;
//   2. joint weights W (WLN, RWLN: Chan & Dubey from H, joint_limit_weights.hpp; else W = I) and
//      row weights S^2 (the task weights, taskRowWeights);
//   3. J~ = S J W^-1/2,  dq = W^-1/2 J~^T (J~ J~^T + a I)^-1 S e   (2-8, 2-12, 2-16, 2-18),
//      with a = a0 (1 - h/h_s) while h = sqrt(det(J~ J~^T)) < h_s (RDLS, RWLN), else a = 0;
//      the rows x rows system is factorised by a preallocated Cholesky (rows < nq here);
//   4. interior guard: a joint whose step would leave [q_min + margin, q_max - margin] is frozen
//      for this iteration (its column weighted out, W^-1 = 0) and the step re-solved, so every
//      iterate stays strictly inside the limits by construction - nothing is clamped;
//   5. q += dq.
// With IkOptions::posture_gain k > 0, step 3 adds the null-space motion (Liegeois)
//   dq_N = k W^-1/2 (I - J~^T (J~ J~^T + a I)^-1 J~) W^-1/2 (q_ref - q)
// towards a reference posture (IkRequest::q_posture, else the joint-range middles), and the
// guard of step 4 applies to the sum.
// After the loop a final guard checks every joint against its limits and reports a violation
// (joint name and value) instead of hiding it. A sample that does not reach every tolerance in
// max_iterations returns NotConverged naming the task farthest outside its tolerance and by how
// much, e.g. "swing foot pose: 3.4 mm from target after 20 iterations".
//
// Momentum tasks (angular momentum about z, d_AM,Z of (3-39)) are velocity-level: with the
// previous sample's posture q_prev and the sample time dt the step must satisfy
//   J_Lz (q - q_prev) = dt L_z,target,
// so the angular momentum of the motion over the sample, J_Lz (q - q_prev)/dt, equals the target
// (usually 0). J_Lz is re-evaluated at every iterate (about the stance sole origin, 3-34).
//
// All matrices are sized in the constructor; solve() allocates nothing on success (a failure
// message is formatted into a std::string).
#include <string_view>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "walk/ik/ik_types.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/global_jacobian.hpp"

namespace walk::ik {

class WholeBodyIk {
 public:
  // Keeps a reference to `model` (it must outlive the solver). Throws std::invalid_argument for an
  // invalid task set (validateTaskSet), a model without legs, options out of range, or momentum
  // tasks in the conventional form.
  WholeBodyIk(const Model& model, TaskSet tasks, IkOptions options = {});

  // Solves one sample in place: q holds the start (e.g. the previous sample's solution) and
  // receives the result. Throws std::invalid_argument on a wrong q / target count or a non-finite
  // input; everything else is in the result.
  const IkResult& solve(const IkRequest& request, Eigen::Ref<Eigen::VectorXd> q);

  // h = sqrt(det(J~ J~^T)) at posture q with unit joint weights (momentum rows excluded): to
  // choose IkOptions::manipulability_threshold for a robot.
  double manipulability(const Eigen::Ref<const Eigen::VectorXd>& q, Side stance, const Pose& X_WS);

  const Model& model() const { return *model_; }
  const TaskSet& tasks() const { return tasks_; }
  const IkOptions& options() const { return options_; }
  void setOptions(const IkOptions& options);
  const IkResult& result() const { return result_; }
  // Index of the task with this label, -1 if none.
  int taskIndex(std::string_view label) const;
  // At the posture solve() returned: kinematics and the Jacobian in use.
  const KinematicsData& kinematics() const { return kin_; }
  const Eigen::MatrixXd& jacobian() const { return J_; }
  // First row of each task in the Jacobian.
  int taskRow(int task) const { return task_row_[task]; }
  // Forget the WLN history (|dH/dq| of the previous iterate), e.g. before an unrelated sample.
  void resetJointWeightHistory() { abs_dH_prev_.setZero(); }

 private:
  void evaluate(const IkRequest& request, const Eigen::Ref<const Eigen::VectorXd>& q, bool momentum_on);
  bool allSatisfied();
  void solveStep(const Eigen::Ref<const Eigen::VectorXd>& q);
  void fail(IkStatus status, const char* what);
  // Sets a JointLimitViolation result naming the first joint of q outside its limits.
  bool reportLimitViolation(const Eigen::Ref<const Eigen::VectorXd>& q, const char* when);

  const Model* model_;
  TaskSet tasks_;
  IkOptions options_;
  int nq_, m_;
  std::vector<int> task_row_;
  KinematicsData kin_;
  GlobalJacobianWorkspace ws_;
  Eigen::MatrixXd J_, J_floating_, Jw_, A_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
  Eigen::MatrixXd A_free_;                 // A without the momentum rows (posture_moves_momentum)
  Eigen::LLT<Eigen::MatrixXd> llt_free_;
  Eigen::VectorXd row_scale_, e_, y_, dq_, dq_sample_, sqrt_winv_, w_, abs_dH_, abs_dH_prev_, q_try_;
  Eigen::VectorXd velocity_box_;  // per joint: the largest |q - q_prev| of this solve (velocity guard)
  Eigen::VectorXd q_mid_, u_null_, y_null_;  // null-space objective: range middles, scratch
  const Eigen::VectorXd* q_posture_ = nullptr;
  std::vector<char> row_active_;
  std::vector<char> momentum_row_;  // rows of momentum tasks (IkOptions::posture_moves_momentum)
  IkResult result_;
  Side stance_ = Side::Left;
  double dt_s_ = 0.005;
};

}  // namespace walk::ik
