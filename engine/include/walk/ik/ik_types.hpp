#pragma once
// Options, per-sample request and result of the whole-body inverse kinematics (section 2.3, 3.6).
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "walk/model/model.hpp"

namespace walk::ik {

// How the joint step is solved from the weighted task rows (section 2.3, NOTES.md):
//  - Rdls: damped least squares whose damping grows as the manipulability falls (2-10..2-12);
//  - Wln:  weighted least norm with the Chan & Dubey joint-limit weights (2-13..2-16);
//  - Rwln: WLN with the RDLS damping (2-17, 2-18).
enum class IkMethod { Rdls, Wln, Rwln };
const char* ikMethodName(IkMethod m);  // "RDLS", "WLN", "RWLN"

// Which Jacobian the iteration linearises with:
//  - FixedFoot: the global F-Jacobian of (3-38)/(3-39), stance sole held, every coupling kept;
//  - Conventional: the block-diagonal Jacobian of (3-1): each chain with its own joints in the
//    pelvis frame, the effect of the stance leg on the other end-effectors ignored.
enum class JacobianForm { FixedFoot, Conventional };
const char* jacobianFormName(JacobianForm f);  // "F-Jacobian", "conventional"

struct IkOptions {
  IkMethod method = IkMethod::Rwln;
  JacobianForm form = JacobianForm::FixedFoot;
  int max_iterations = 20;
  // Steps taken even when the start already satisfies every tolerance. 0 is the "acceptable
  // error" rule of Fig. 3-4 (a knot within tolerance is not iterated); 1 gives a trajectory
  // without the tolerance-sized staircase that 0 leaves in a warm-started sequence (its finite
  // differences would be jerky).
  int min_iterations = 0;
  // A task is satisfied when the norm of its error is at most its tolerance ("acceptable error").
  double position_tolerance_m = 2e-4;        // 0.2 mm (section 3.3, Fig. 3-4)
  double orientation_tolerance_rad = 1e-3;
  double momentum_tolerance = 1e-3;          // [kg m^2/s] or [kg m/s] for the momentum tasks
  // RDLS (2-12): damping a = a0 (1 - h/h_s) while h = sqrt(det(J~ J~^T)) < h_s, J~ the weighted
  // Jacobian; 0 otherwise. h_s <= 0 switches damping off (see WholeBodyIk::manipulability()).
  double damping_max = 1e-4;                 // a0 [same units as J~ J~^T]
  double manipulability_threshold = 0.0;     // h_s
  // Always-on regularisation of the normal matrix, relative to its largest diagonal entry, so a
  // plain pseudoinverse (WLN) stays defined at a singular posture.
  double regularisation = 1e-12;
  // WLN: true is Chan & Dubey's rule (w = 1 + |dH/dq| only while |dH/dq| grows, else 1);
  // false weights every joint 1 + |dH/dq| always. The switch makes the weights, and so a
  // warm-started joint trajectory, jump between samples near a limit; the walk planner uses false.
  bool wln_direction_rule = true;
  // With the direction rule: > 0 blends it over this relative change of |dH/dq| per iterate
  // (blendedChanDubeyWeights) so the weights change continuously; 0 is the hard switch.
  double wln_direction_blend = 0.0;
  // WLN: |dH/dq| is capped here, so a joint at a limit has a large but finite weight.
  double max_joint_weight = 1e8;
  // Interior guard: every iterate keeps this distance from both limits (the joint is frozen for
  // an iteration whose step would cross it).
  double limit_margin_rad = 1e-6;
  // Velocity guard: with IkRequest::q_prev, every iterate keeps each joint within
  // velocity_limit_fraction x its URDF velocity limit x dt_s of q_prev (the joint is frozen for an
  // iteration whose step would leave that box, as for the position limits), so a planned or
  // commanded joint trajectory never moves faster than its limits; the other joints take over the
  // tasks. Joints with no or a placeholder limit (walk::velocityLooksLikePlaceholder) are not
  // guarded. 0 (the default) switches the guard off: the offline planner (`walk-plan steps`) sets 1;
  // the closed loop's IK leaves it off (with it the adult's 15 cm stairs stopped 0.1 s into the
  // first swing up: its 6 rad/s hip and knee cannot lift the foot over the riser in that time).
  double velocity_limit_fraction = 0.0;
  // Secondary objective in the null space of the tasks (Liegeois' projected gradient): every
  // iteration also moves q by  dq_N = k W^-1/2 (I - J~^T (J~ J~^T + a I)^-1 J~) W^-1/2 (q_ref - q),
  // the gradient of the posture cost 1/2 |q - q_ref|^2 scaled by the WLN metric and projected on
  // the tasks' null space, so the redundant joints (waist, arms, neck) return towards q_ref
  // without disturbing any task, instead of drifting to a limit. q_ref is IkRequest::q_posture,
  // else the middle of each joint's range (joint-limit avoidance). k = posture_gain in [0, 1]:
  // the share of the posture error removed per iteration; 0 switches it off.
  double posture_gain = 0.0;
  // Per-joint weight of that objective (size nq, each >= 0; empty: every joint 1): e.g. only the
  // waist pulled back towards q_ref, the other joints left free.
  Eigen::VectorXd posture_weights;
  // With momentum rows (the L_z row): the posture objective is projected on the null space of the
  // other tasks only (the momentum rows decoupled), so its motion keeps its own angular momentum.
  // Projected on every row, a yaw the L_z row left in the waist can only return by turning another
  // upper-body joint the other way (the neck, the arms): the row conserves the upper body's yaw
  // against the legs, so the pull moves the drift around instead of removing it. Let through, the
  // return adds J_Lz dq_N (small: k of the posture error per iteration) to the sample's L_z. No
  // effect without posture_gain or momentum rows.
  bool posture_moves_momentum = false;
  // Joints (q indices) the IK never moves: their columns are left out of every step, e.g. the
  // adult's fingers, which no walking task needs and which the COG and L_z rows would otherwise
  // swing about at their tiny masses.
  std::vector<int> locked_joints;
};

// Target of one task, the field used depends on the task kind (walk::TaskKind):
//   FramePosition, Cog             p_W
//   FrameOrientation               R_W
//   FramePose                      p_W, R_W
//   ChainOrientation               R_RF: the frame's orientation relative to the root (pelvis).
//                                  For the stance sole (3-39) this sets the pelvis orientation:
//                                  R_RF = R_WPelvis,target^T R_WStanceSole.
//   LinearMomentum, AngularMomentum  momentum_W: the momentum the joint step of one sample must
//   AngularMomentumZ                 produce (z component for the 1-row task), see WholeBodyIk.
struct IkTaskTarget {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_W = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d R_RF = Eigen::Matrix3d::Identity();
  Eigen::Vector3d momentum_W = Eigen::Vector3d::Zero();
};

// One sample to solve.
struct IkRequest {
  Side stance = Side::Left;
  Pose X_WS;                                 // stance sole pose in world (held fixed)
  std::span<const IkTaskTarget> targets;     // one per task of the solver's TaskSet, in order
  // Posture of the previous sample, dt_s before: needed by the momentum tasks (velocity level).
  // nullptr switches the momentum tasks off for this solve (e.g. a static initial posture).
  const Eigen::VectorXd* q_prev = nullptr;
  double dt_s = 0.005;
  // Reference posture of the null-space objective (IkOptions::posture_gain); nullptr: the middle
  // of each joint's range.
  const Eigen::VectorXd* q_posture = nullptr;
};

enum class IkStatus { Converged, NotConverged, JointLimitViolation };

struct IkTaskResidual {
  double position_m = 0.0;       // position error norm (position, pose, COG tasks)
  double orientation_rad = 0.0;  // orientation error angle (orientation, pose, chain tasks)
  double momentum = 0.0;         // momentum error norm (momentum tasks)
  bool active = true;            // false: momentum task switched off (no q_prev)
  bool satisfied = false;
};

struct IkResult {
  IkStatus status = IkStatus::NotConverged;
  bool success() const { return status == IkStatus::Converged; }
  int iterations = 0;                        // joint steps taken (0: the start already satisfied)
  std::vector<IkTaskResidual> residuals;     // per task, at the returned posture
  int failed_task = -1;                      // the task farthest outside its tolerance
  int violating_joint = -1;                  // q index of a joint outside its limits
  double violating_value_rad = 0.0;
  double manipulability = 0.0;               // h at the last iteration
  double damping = 0.0;                      // a at the last iteration
  int frozen_joints = 0;                     // joints frozen by the interior guard, summed over iterations
  int velocity_limited_joint = -1;           // q index of the last joint the velocity guard held, -1: none
  std::string message;                       // empty on success, else what failed and by how much
};

}  // namespace walk::ik
