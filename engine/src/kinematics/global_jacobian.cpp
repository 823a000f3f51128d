#include "walk/kinematics/global_jacobian.hpp"

#include <stdexcept>

#include "column_rules.hpp"
#include "walk/kinematics/cog_jacobian.hpp"
#include "walk/kinematics/frame_jacobian.hpp"

namespace walk {

namespace {

bool usesFrame(TaskKind k) {
  return k == TaskKind::FramePosition || k == TaskKind::FrameOrientation || k == TaskKind::FramePose ||
         k == TaskKind::ChainOrientation;
}

bool usesMomentum(TaskKind k) {
  return k == TaskKind::LinearMomentum || k == TaskKind::AngularMomentum || k == TaskKind::AngularMomentumZ;
}

std::string describe(const TaskSet& tasks, size_t t) {
  const std::string& label = tasks.tasks[t].label;
  return "task " + std::to_string(t) + (label.empty() ? std::string() : " ('" + label + "')");
}

int resolveFrame(const Model& model, const JacobianRoot& root, int frame) {
  if (frame == kStanceSoleFrame) return model.legs[index(root.stance)].sole_frame;
  if (frame == kSwingSoleFrame) return model.legs[index(otherSide(root.stance))].sole_frame;
  return frame;
}



}  // namespace

int taskRows(TaskKind kind) {
  switch (kind) {
    case TaskKind::FramePose: return 6;
    case TaskKind::AngularMomentumZ: return 1;
    default: return 3;
  }
}

int TaskSet::rows() const {
  int r = 0;
  for (const Task& t : tasks) r += taskRows(t.kind);
  return r;
}

void validateTaskSet(const Model& model, const TaskSet& tasks) {
  for (size_t t = 0; t < tasks.tasks.size(); ++t) {
    const Task& task = tasks.tasks[t];
    if (!(task.weight > 0.0))
      throw std::invalid_argument(describe(tasks, t) + ": weight must be positive, got " + std::to_string(task.weight));
    const bool symbolic = task.frame == kStanceSoleFrame || task.frame == kSwingSoleFrame;
    if ((symbolic || usesMomentum(task.kind)) && !model.hasLegs())
      throw std::invalid_argument(describe(tasks, t) + ": needs the stance sole, but robot '" + model.name +
                                  "' has no legs");
    if (!usesFrame(task.kind) || symbolic) continue;
    if (task.frame != -1 && (task.frame < 0 || task.frame >= static_cast<int>(model.frames.size())))
      throw std::invalid_argument(describe(tasks, t) + ": frame index " + std::to_string(task.frame) +
                                  " is out of range (robot '" + model.name + "' has " +
                                  std::to_string(model.frames.size()) + " frames)");
    if (task.frame == -1 && (task.body < 0 || task.body >= static_cast<int>(model.bodies.size())))
      throw std::invalid_argument(describe(tasks, t) + ": names neither a frame nor a body (body index " +
                                  std::to_string(task.body) + ", robot '" + model.name + "' has " +
                                  std::to_string(model.bodies.size()) + " bodies)");
  }
}

GlobalJacobianWorkspace::GlobalJacobianWorkspace(const Model& model)
    : momentum(model), J_P(3, model.nq() + 6), J_L(3, model.nq() + 6) {}

void assembleGlobalJacobian(const Model& model, const KinematicsData& kin, const JacobianRoot& root,
                            const TaskSet& tasks, GlobalJacobianWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> J) {
  const int nv = root.nv(model);
  detail::checkJacobianSize("assembleGlobalJacobian", J.rows(), J.cols(), tasks.rows(), nv);
  if (ws.J_P.cols() != model.nq() + 6)
    throw std::invalid_argument("assembleGlobalJacobian: workspace was not built for robot '" + model.name + "'");
  validateTaskSet(model, tasks);
  bool momentum_done = false;
  auto momentum = [&]() {
    if (momentum_done) return;
    auto J_P = ws.J_P.leftCols(nv);
    auto J_L = ws.J_L.leftCols(nv);
    momentumJacobians(model, kin, root, ws.momentum, J_P, J_L);
    // About the support point: the stance sole origin (2-34, 3-34).
    shiftAngularMomentumJacobian(kin.p_WCog, kin.X_WF[model.legs[index(root.stance)].sole_frame].p, J_P, J_L);
    momentum_done = true;
  };
  J.setZero();  // once, contiguous; the frame tasks below write only their nonzero entries
  int row = 0;
  for (const Task& task : tasks.tasks) {
    const int k = taskRows(task.kind);
    auto rows = J.middleRows(row, k);
    const int frame = resolveFrame(model, root, task.frame);
    const int body = frame >= 0 ? model.frames[frame].body : task.body;
    // The task point (frame tasks only; COG and momentum tasks name no body).
    const Eigen::Vector3d& p_W = frame >= 0 ? kin.X_WF[frame].p : kin.X_WB[body >= 0 ? body : 0].p;
    switch (task.kind) {
      case TaskKind::FramePosition: detail::pointJacobianNonzeros(model, kin, body, p_W, root, J, row, -1); break;
      case TaskKind::FrameOrientation: detail::pointJacobianNonzeros(model, kin, body, p_W, root, J, -1, row); break;
      case TaskKind::FramePose: detail::pointJacobianNonzeros(model, kin, body, p_W, root, J, row, row + 3); break;
      case TaskKind::ChainOrientation: detail::chainOrientationNonzeros(model, kin, body, root, rows); break;
      case TaskKind::Cog: cogJacobian(model, kin, root, rows); break;
      case TaskKind::LinearMomentum: momentum(); rows = ws.J_P.leftCols(nv); break;
      case TaskKind::AngularMomentum: momentum(); rows = ws.J_L.leftCols(nv); break;
      case TaskKind::AngularMomentumZ: momentum(); rows = ws.J_L.block(2, 0, 1, nv); break;
    }
    row += k;
  }
}

void taskRowWeights(const TaskSet& tasks, Eigen::Ref<Eigen::VectorXd> w) {
  if (w.size() != tasks.rows())
    throw std::invalid_argument("taskRowWeights: w has " + std::to_string(w.size()) + " entries, the task set has " +
                                std::to_string(tasks.rows()) + " rows");
  int row = 0;
  for (const Task& t : tasks.tasks) {
    const int k = taskRows(t.kind);
    w.segment(row, k).setConstant(t.weight);
    row += k;
  }
}

TaskSet makeBipedTaskSet(const Model& model, const std::vector<std::string>& limb_frames) {
  if (!model.hasLegs())
    throw std::invalid_argument("makeBipedTaskSet: robot '" + model.name + "' has no legs");
  TaskSet set;
  set.tasks.push_back({TaskKind::ChainOrientation, kStanceSoleFrame, -1, 1.0, "stance foot orientation"});
  set.tasks.push_back({TaskKind::FramePose, kSwingSoleFrame, -1, 1.0, "swing foot pose"});
  for (const std::string& name : limb_frames) {
    const int f = model.frameIndex(name);
    const int b = f >= 0 ? -1 : model.bodyIndex(name);
    if (f >= 0 || b >= 0) set.tasks.push_back({TaskKind::FramePosition, f, b, 1.0, name + " position"});
  }
  set.tasks.push_back({TaskKind::Cog, -1, -1, 1.0, "COG"});
  set.tasks.push_back({TaskKind::AngularMomentumZ, -1, -1, 1.0, "angular momentum z"});
  return set;
}

}  // namespace walk
