#pragma once
// The conventional block-diagonal Jacobian (3-1), the comparison mode of section 3.3.
//
// Each chain (leg, arm, head) is linearised with its own joints from the pelvis, as if the pelvis
// stood still: the rows of a task are the joint columns of the floating-base Jacobian (3-5), so
// the stance leg's effect on the other end-effectors (the F-Jacobian blocks J_f->X of (3-9)) is
// missing. A task on the root body (the pelvis) becomes the stance leg's own block: the stance
// sole's joint columns, with the error of task_error.hpp's pelvis-held view. COG rows: no chain
// carries the COG in (3-1); the stance leg places the body over the foot, so the COG rows are the
// stance chain's F-form Jacobian of the pelvis origin relative to the held sole (3-6..3-8), zero
// for every other joint (the swing leg's, arms' and waist's effect on the COG is ignored, as is
// the stance leg's effect on the other end-effectors). Momentum tasks are not part of (3-1).
#include <Eigen/Core>

#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/global_jacobian.hpp"

namespace walk::ik {

// J: tasks.rows() x nq; J_floating: scratch of tasks.rows() x (nq + 6). Needs `kin` at the current
// posture. No allocation. Throws std::invalid_argument for a momentum task or a wrong size.
void assembleConventionalJacobian(const Model& model, const KinematicsData& kin, Side stance, const TaskSet& tasks,
                                  GlobalJacobianWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> J_floating,
                                  Eigen::Ref<Eigen::MatrixXd> J);

}  // namespace walk::ik
