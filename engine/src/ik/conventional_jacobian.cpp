#include "walk/ik/conventional_jacobian.hpp"

#include <stdexcept>
#include <string>

#include "walk/ik/task_error.hpp"
#include "walk/kinematics/frame_jacobian.hpp"

namespace walk::ik {

void assembleConventionalJacobian(const Model& model, const KinematicsData& kin, Side stance, const TaskSet& tasks,
                                  GlobalJacobianWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> J_floating,
                                  Eigen::Ref<Eigen::MatrixXd> J) {
  const int nq = model.nq();
  const int m = tasks.rows();
  if (J.rows() != m || J.cols() != nq || J_floating.rows() != m || J_floating.cols() != nq + 6)
    throw std::invalid_argument("assembleConventionalJacobian: outputs are " + std::to_string(J.rows()) + " x " +
                                std::to_string(J.cols()) + " and " + std::to_string(J_floating.rows()) + " x " +
                                std::to_string(J_floating.cols()) + ", expected " + std::to_string(m) + " x " +
                                std::to_string(nq) + " and " + std::to_string(m) + " x " + std::to_string(nq + 6));
  for (size_t t = 0; t < tasks.tasks.size(); ++t)
    if (isMomentumTask(tasks.tasks[t].kind))
      throw std::invalid_argument("assembleConventionalJacobian: task " + std::to_string(t) + " ('" +
                                  tasks.tasks[t].label + "') is a momentum task, which the conventional Jacobian (3-1) has no rows for");
  const JacobianRoot floating{JacobianRoot::Kind::FloatingBase, stance};
  assembleGlobalJacobian(model, kin, floating, tasks, ws, J_floating);
  // Root-body tasks: the stance leg's block (the sole moved from the held pelvis).
  const int sole = model.legs[index(stance)].sole_frame;
  const int foot = model.frames[sole].body;
  int row = 0;
  for (const Task& task : tasks.tasks) {
    const int k = taskRows(task.kind);
    if (task.kind != TaskKind::ChainOrientation && task.kind != TaskKind::Cog && taskBody(model, stance, task) == 0) {
      const JacobianRows rows = task.kind == TaskKind::FramePosition      ? JacobianRows::Position
                                : task.kind == TaskKind::FrameOrientation ? JacobianRows::Orientation
                                                                          : JacobianRows::Pose;
      pointJacobian(model, kin, foot, kin.X_WF[sole].p, floating, rows, J_floating.middleRows(row, k));
    }
    row += k;
  }
  J = J_floating.rightCols(nq);
  // COG rows: in (3-1) no chain carries the COG; the stance leg places the body over the foot,
  // so the COG is moved by the stance leg alone, with its block the stance chain's F-form
  // Jacobian of the pelvis origin relative to the held sole (3-6..3-8). Every other column is
  // zero: what the swing leg, arms and waist do to the COG, and the rotation of the upper body
  // about the pelvis, are left out (they are the couplings the F-Jacobian's COG rows keep).
  const JacobianRoot fixed = JacobianRoot::fixedFoot(stance);
  row = 0;
  for (const Task& task : tasks.tasks) {
    const int k = taskRows(task.kind);
    if (task.kind == TaskKind::Cog) pointJacobian(model, kin, 0, kin.X_WB[0].p, fixed, JacobianRows::Position, J.middleRows(row, k));
    row += k;
  }
}

}  // namespace walk::ik
