#include "walk/ik/task_error.hpp"

namespace walk::ik {

int resolveTaskFrame(const Model& model, Side stance, const Task& task) {
  if (task.frame == kStanceSoleFrame) return model.legs[index(stance)].sole_frame;
  if (task.frame == kSwingSoleFrame) return model.legs[index(otherSide(stance))].sole_frame;
  return task.frame;
}

int taskBody(const Model& model, Side stance, const Task& task) {
  switch (task.kind) {
    case TaskKind::FramePosition:
    case TaskKind::FrameOrientation:
    case TaskKind::FramePose:
    case TaskKind::ChainOrientation: {
      const int f = resolveTaskFrame(model, stance, task);
      return f >= 0 ? model.frames[f].body : task.body;
    }
    default: return -1;
  }
}

bool isMomentumTask(TaskKind k) {
  return k == TaskKind::LinearMomentum || k == TaskKind::AngularMomentum || k == TaskKind::AngularMomentumZ;
}
bool hasPositionRows(TaskKind k) {
  return k == TaskKind::FramePosition || k == TaskKind::FramePose || k == TaskKind::Cog;
}
bool hasOrientationRows(TaskKind k) {
  return k == TaskKind::FrameOrientation || k == TaskKind::FramePose || k == TaskKind::ChainOrientation;
}

namespace {

// Element-wise copy of a 3-vector into rows [offset, offset + 3) (no packet loads on a Ref).
void put3(Eigen::Ref<Eigen::VectorXd> e, int offset, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) e(offset + i) = v(i);
}

Pose taskPose(const Model& model, const KinematicsData& kin, Side stance, const Task& task) {
  const int f = resolveTaskFrame(model, stance, task);
  return f >= 0 ? kin.X_WF[f] : kin.X_WB[task.body];
}

}  // namespace

void taskError(const Model& model, const KinematicsData& kin, Side stance, JacobianForm form, const Task& task,
               const IkTaskTarget& target, const Eigen::Ref<const Eigen::MatrixXd>& J_task,
               const Eigen::Ref<const Eigen::VectorXd>& dq_sample, double dt_s, Eigen::Ref<Eigen::VectorXd> e,
               IkTaskResidual& residual) {
  residual.position_m = 0.0;
  residual.orientation_rad = 0.0;
  residual.momentum = 0.0;
  switch (task.kind) {
    case TaskKind::Cog: {
      const Eigen::Vector3d err = target.p_W - kin.p_WCog;
      put3(e, 0, err);
      residual.position_m = err.norm();
      return;
    }
    case TaskKind::ChainOrientation: {
      const Eigen::Matrix3d& R_WR = kin.X_WB[0].R;
      const Eigen::Matrix3d R_RF = R_WR.transpose() * taskPose(model, kin, stance, task).R;
      const Eigen::Vector3d err_R = rotationError(target.R_RF, R_RF);
      put3(e, 0, R_WR * err_R);
      residual.orientation_rad = err_R.norm();
      return;
    }
    case TaskKind::LinearMomentum:
    case TaskKind::AngularMomentum: {
      for (int i = 0; i < 3; ++i) e(i) = dt_s * target.momentum_W(i) - J_task.row(i).dot(dq_sample);
      residual.momentum = e.norm() / dt_s;
      return;
    }
    case TaskKind::AngularMomentumZ: {
      const double achieved = J_task.row(0).dot(dq_sample);
      e(0) = dt_s * target.momentum_W.z() - achieved;
      residual.momentum = std::abs(e(0)) / dt_s;
      return;
    }
    case TaskKind::FramePosition:
    case TaskKind::FrameOrientation:
    case TaskKind::FramePose: break;
  }
  // Frame tasks.
  const Pose X_WF = taskPose(model, kin, stance, task);
  const bool pos = task.kind != TaskKind::FrameOrientation;
  const bool rot = task.kind != TaskKind::FramePosition;
  const Eigen::Vector3d e_p = target.p_W - X_WF.p;
  const Eigen::Vector3d e_R = rot ? rotationError(target.R_W, X_WF.R) : Eigen::Vector3d::Zero();
  residual.position_m = pos ? e_p.norm() : 0.0;
  residual.orientation_rad = rot ? e_R.norm() : 0.0;
  const int body = taskBody(model, stance, task);
  if (form == JacobianForm::Conventional && body == 0) {
    // Pelvis-held view of the stance leg (3-1): where the stance sole should be relative to the
    // root frame F so that F reaches its target.
    const Pose& X_WS = kin.X_WF[model.legs[index(stance)].sole_frame];
    const Eigen::Matrix3d R_WFt = rot ? target.R_W : X_WF.R;
    const Eigen::Vector3d p_WFt = pos ? target.p_W : X_WF.p;
    // X_WS_des = X_WF * X_WFt^-1 * X_WS
    const Eigen::Matrix3d R_rel = X_WF.R * R_WFt.transpose();
    const Eigen::Vector3d p_des = X_WF.p + R_rel * (X_WS.p - p_WFt);
    const Eigen::Matrix3d R_des = R_rel * X_WS.R;
    int row = 0;
    if (pos) put3(e, row, p_des - X_WS.p), row += 3;
    if (rot) put3(e, row, rotationError(R_des, X_WS.R));
    return;
  }
  int row = 0;
  if (pos) put3(e, row, e_p), row += 3;
  if (rot) put3(e, row, e_R);
}

}  // namespace walk::ik
