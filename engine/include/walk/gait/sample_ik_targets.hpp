// Gait sample -> whole-body IK targets: the task stack of (3-39) and its targets for one gait
// sample, the one form used by the walk planner (offline), the planned motion (feed-forward
// look-ahead) and the walking controller (per control cycle).
//
// Tasks, in order: 0 stance-sole orientation relative to the pelvis (R_RF, the pelvis upright
// with the gait's heading), 1 swing-sole pose, 2 .. 2+n_limbs-1 the limbs (a fixed offset from
// the COG in the pelvis-heading frame), the COG, and optionally L_z about the stance sole (3-34)
// with target m ((c - p_S) x c_dot)_z + I_zz psi_dot: the COG's orbital momentum plus the spin of
// the turning pelvis heading psi (I_zz the whole body's vertical inertia about the COG at the
// last IK posture). Zero spin (the orbital part alone) winds the waist yaw onto its limit over a
// 90-degree turn; on a straight walk psi_dot = 0 and both are the same.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "walk/gait/gait_generator.hpp"
#include "walk/ik/ik_types.hpp"
#include "walk/kinematics/global_jacobian.hpp"
#include "walk/model/model.hpp"
#include "walk/model/pose.hpp"

namespace walk::gait {

// Where the rows of the task stack are.
struct GaitTaskLayout {
  int n_limbs = 0;
  int cog_task = 2;
  int lz_task = -1;  // -1: no L_z row
};

struct GaitTasks {
  TaskSet tasks;
  GaitTaskLayout layout;
};

// makeBipedTaskSet(model, limb_frames) with the L_z row (weight angular_momentum_weight) kept
// or dropped.
GaitTasks makeGaitTasks(const Model& model, const std::vector<std::string>& limb_frames,
                        bool angular_momentum_task, double angular_momentum_weight);

// What the IK is asked to reach for one sample. The planners use the sample as planned
// (plannedPlacement); the controller moves the soles and the COG (start blend, drift and height
// corrections) and solves in a frame turned by R_IkW about the stance foothold.
struct SamplePlacement {
  Pose X_WStance, X_WSwing;
  Eigen::Vector3d p_WCog = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_WPelvis = Eigen::Matrix3d::Identity();  // the gait's pelvis heading (yaw)
  // The IK's frame from the world, when the IK solves in a turned frame (the controller's); the
  // planners solve in the world frame (unset).
  std::optional<Eigen::Matrix3d> R_IkW;
};
SamplePlacement plannedPlacement(const GaitSample& s);

// Whole-body (locked) rotational inertia about the vertical axis through the COG [kg m^2]:
// sum over the bodies of (R I_Com R^T)_zz + m (r_x^2 + r_y^2), r = body COM - COG. No allocation.
double verticalInertiaAboutCog(const Model& model, const KinematicsData& kin);

// The pelvis heading's rate from `prev` to `s`, dt_s apart (wrapped to (-pi, pi] first) [rad/s].
double headingRate(const GaitSample& prev, const GaitSample& s, double dt_s);

// Fills targets (one per task of the layout's stack) for sample s placed as `placed`.
// yaw_rate_rad_s: psi_dot for the L_z spin term (0 for a first sample); kin_last: the last IK
// posture's kinematics (its vertical inertia, evaluated only when the L_z row exists and
// psi_dot != 0); limb_offset_P: one offset per limb task. No allocation.
void setSampleIkTargets(const Model& model, const GaitTaskLayout& layout, const GaitSample& s,
                        const SamplePlacement& placed, double yaw_rate_rad_s,
                        const KinematicsData& kin_last,
                        std::span<const Eigen::Vector3d> limb_offset_P,
                        std::span<ik::IkTaskTarget> targets);

// The IK request of sample s as planned: its stance sole held at its foothold, `targets` (kept
// by reference), dt_s; q_prev and q_posture unset (the caller sets them).
ik::IkRequest sampleIkRequest(const GaitSample& s, std::span<const ik::IkTaskTarget> targets, double dt_s);

}  // namespace walk::gait
