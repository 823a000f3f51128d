#pragma once
// A standing start for IK tests: the crouched posture and the targets that hold it, for a task set.
#include <vector>

#include "walk/ik/initial_posture.hpp"
#include "walk/ik/whole_body_ik.hpp"
#include "walk/kinematics/forward_kinematics.hpp"

namespace walk::ik::test {

// Targets of `tasks` read from the posture q (stance sole fixed at X_WS): every task is satisfied
// at q; momentum targets 0.
inline std::vector<IkTaskTarget> targetsAt(const Model& model, const TaskSet& tasks, const Eigen::VectorXd& q,
                                           Side stance, const Pose& X_WS) {
  KinematicsData kin(model);
  forwardKinematicsFixedFoot(model, q, stance, X_WS, kin);
  std::vector<IkTaskTarget> out(tasks.tasks.size());
  for (size_t t = 0; t < tasks.tasks.size(); ++t) {
    const Task& task = tasks.tasks[t];
    int f = task.frame;
    if (f == kStanceSoleFrame) f = model.legs[index(stance)].sole_frame;
    if (f == kSwingSoleFrame) f = model.legs[index(otherSide(stance))].sole_frame;
    const Pose X = f >= 0 ? kin.X_WF[f] : (task.body >= 0 ? kin.X_WB[task.body] : Pose{});
    out[t].p_W = task.kind == TaskKind::Cog ? kin.p_WCog : X.p;
    out[t].R_W = X.R;
    out[t].R_RF = kin.X_WB[0].R.transpose() * X.R;
  }
  return out;
}

struct Standing {
  InitialPosture posture;
  IkRequest request(const std::vector<IkTaskTarget>& targets) const {
    IkRequest r;
    r.stance = Side::Left;
    r.X_WS = posture.X_WSole[0];
    r.targets = targets;
    return r;
  }
};

inline Standing standing(const Model& model) {
  return {solveCrouchedPosture(model, model.name == "adult" ? 0.06 : 0.02)};
}

}  // namespace walk::ik::test
