#pragma once
// The global Jacobian (3-38): the rows of a chosen task set stacked into one preallocated matrix,
// and the task stack of (3-39) used for the biped.
//
// Tasks name frames by index, or symbolically by kStanceSoleFrame / kSwingSoleFrame, which are
// resolved from JacobianRoot::stance at assembly time: the same TaskSet serves either stance foot,
// so switching the stance foot at run time rebuilds nothing (the point of the F-Jacobian).
// Rows are unweighted; taskRowWeights() gives each row its task's weight for a weighted solve.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/jacobian_root.hpp"
#include "walk/kinematics/momentum_jacobian.hpp"

namespace walk {

enum class TaskKind {
  FramePosition,     // 3 rows: linear velocity of the frame origin (3-5 / 3-8)
  FrameOrientation,  // 3 rows: angular velocity of the frame (3-5 / 3-7)
  FramePose,         // 6 rows: position rows then orientation rows
  ChainOrientation,  // 3 rows: angular velocity relative to the root, conventional (3-5); J_stance of (3-39)
  Cog,               // 3 rows: COG velocity (3-17, 3-18)
  LinearMomentum,    // 3 rows: P (3-22, 3-23)
  AngularMomentum,   // 3 rows: angular momentum about the support point (stance sole origin) (3-35, 3-36)
  AngularMomentumZ,  // 1 row: its z component, d_AM,Z of (3-39)
};

// Frames resolved from the stance side at assembly time.
inline constexpr int kStanceSoleFrame = -2;
inline constexpr int kSwingSoleFrame = -3;

// A frame task names a model frame (`frame`, index or kStanceSoleFrame / kSwingSoleFrame) or,
// with frame == -1, the frame of a body (`body`: its joint frame, e.g. a head link that carries
// no extra frame). COG and momentum tasks use neither.
struct Task {
  TaskKind kind = TaskKind::FramePosition;
  int frame = -1;
  int body = -1;
  double weight = 1.0;   // relative weight of the task's rows (dimensionless)
  std::string label;     // for messages, e.g. "swing foot pose"
};

int taskRows(TaskKind kind);

struct TaskSet {
  std::vector<Task> tasks;
  int rows() const;
};

// Checks every task against the model (frame / body indices, legs for symbolic frames and for
// the momentum tasks' support point, weights > 0);
// throws std::invalid_argument naming the task (index and label) and the bad value.
void validateTaskSet(const Model& model, const TaskSet& tasks);

// Scratch for the assembly; sized once from the model.
struct GlobalJacobianWorkspace {
  explicit GlobalJacobianWorkspace(const Model& model);
  MomentumData momentum;
  Eigen::MatrixXd J_P;  // 3 x (nq + 6), left root.nv columns used
  Eigen::MatrixXd J_L;  // 3 x (nq + 6)
};

// Stacks the rows of `tasks` (in order) into J (tasks.rows() x root.nv(model)). Needs `kin` at
// the current posture. No allocation; throws std::invalid_argument on a bad task or size.
void assembleGlobalJacobian(const Model& model, const KinematicsData& kin, const JacobianRoot& root,
                            const TaskSet& tasks, GlobalJacobianWorkspace& ws, Eigen::Ref<Eigen::MatrixXd> J);

// Each row's weight (the weight of the task it belongs to); w has tasks.rows() entries.
void taskRowWeights(const TaskSet& tasks, Eigen::Ref<Eigen::VectorXd> w);

// The task stack of (3-39) for a biped: stance-foot orientation (3, ChainOrientation), swing-foot
// pose (6), the position (3) of every name in `limb_frames` the model has as a frame, or else as a
// body (arms and head), the COG (3) and the angular momentum about z (1). Throws std::invalid_argument if the model has no legs.
TaskSet makeBipedTaskSet(const Model& model,
                         const std::vector<std::string>& limb_frames = {"l_hand", "r_hand", "head"});

}  // namespace walk
