#pragma once
// The error of one task at the current posture: the right-hand side dx of the IK step
// J dq = dx (2-8), and its norms, which are what the tolerances are checked against.
//
//   position rows        p_target - p                                   (world)
//   orientation rows     log(R_target R^T)                              (world, pelvis.hpp rotationError)
//   chain orientation    R_WR log(R_RF,target R_RF^T),  R_RF = R_WR^T R_WF  (relative to the root)
//   momentum rows        dt m_target - J_m (q - q_prev)
//
// Momentum is a velocity-level quantity (3-20, 3-36): over one sample of length dt the joint step
// q - q_prev produces the momentum J_m (q - q_prev)/dt, so the position-level IK of one sample
// asks J_m (q_new - q_prev) = dt m_target and the residual is |J_m (q - q_prev)/dt - m_target|.
//
// Conventional form (3-1): a task on the root body (the pelvis) has no joint of its own; its
// chain is the stance leg seen from the pelvis, so its rows move the stance sole with the pelvis
// held: the sole is asked to reach X_WF X_FS,target with X_FS,target = X_WF,target^-1 X_WS
// (pelvis-held view). Its residual is still the true world error of the root frame.
#include <Eigen/Core>

#include "walk/ik/ik_types.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/global_jacobian.hpp"

namespace walk::ik {

// The model frame a task names (symbolic soles resolved from `stance`), or -1 for a body task.
int resolveTaskFrame(const Model& model, Side stance, const Task& task);
// The body that carries the task point (frame tasks), -1 for COG / momentum tasks.
int taskBody(const Model& model, Side stance, const Task& task);
bool isMomentumTask(TaskKind kind);
bool hasPositionRows(TaskKind kind);     // FramePosition, FramePose, Cog
bool hasOrientationRows(TaskKind kind);  // FrameOrientation, FramePose, ChainOrientation

// Fills e (taskRows(task.kind) entries) and the residual norms of `task` (residual.satisfied is
// not set). J_task: the task's rows of the Jacobian in use (needed by the momentum tasks);
// dq_sample = q - q_prev (momentum tasks; ignored otherwise). No allocation.
void taskError(const Model& model, const KinematicsData& kin, Side stance, JacobianForm form, const Task& task,
               const IkTaskTarget& target, const Eigen::Ref<const Eigen::MatrixXd>& J_task,
               const Eigen::Ref<const Eigen::VectorXd>& dq_sample, double dt_s, Eigen::Ref<Eigen::VectorXd> e,
               IkTaskResidual& residual);

}  // namespace walk::ik
