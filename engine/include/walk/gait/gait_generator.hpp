// Gait generation: footstep plan on 3D terrain -> per-sample task targets for the whole-body IK
// (feet, ZMP, COG). Pipeline (all before the IK):
//   validatePlan -> SupportSchedule (SSP/DSP) -> footholds on the terrain -> 3D ZMP reference
//   (9th-degree joins) -> COG height c_z(t) -> LQSI over the whole walk (+ padding so it ends at
//   rest) for the horizontal COG (chapter 4) -> swing-foot trajectories -> GaitSample per dt.
#pragma once

#include <array>
#include <vector>

#include "walk/gait/cog_height.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/support_schedule.hpp"
#include "walk/gait/swing_trajectory.hpp"
#include "walk/gait/zmp_reference_builder.hpp"
#include "walk/lqsi/lqsi_controller.hpp"
#include "walk/model/pose.hpp"

namespace walk::gait {

// Targets at one sample t_s = k dt_s. World frame W: x forward, y left, z up.
struct GaitSample {
  double t_s = 0.0;
  SupportPhase phase = SupportPhase::dsp;
  Side stance = Side::Left;   // F-Jacobian stance: in DSP the foot the weight moves to
  int step = -1;              // plan step in progress (-1: initial DSP, steps.size(): final DSP)
  double phase_progress = 0.0;  // 0..1 through the current SSP/DSP
  Pose X_WLeftSole, X_WRightSole;  // sole frames l_sole / r_sole
  Eigen::Vector3d v_WLeftSole = Eigen::Vector3d::Zero(), v_WRightSole = Eigen::Vector3d::Zero();  // linear
  Eigen::Vector3d w_WLeftSole = Eigen::Vector3d::Zero(), w_WRightSole = Eigen::Vector3d::Zero();  // angular
  Eigen::Vector3d p_WZmpRef = Eigen::Vector3d::Zero();    // reference ZMP (z: ground under the support)
  Eigen::Vector3d p_WZmpModel = Eigen::Vector3d::Zero();  // LQSI model ZMP (state p; z as the reference)
  Eigen::Vector3d p_WCog = Eigen::Vector3d::Zero();  // x, y from the LQSI, z from the COG-height mode
  Eigen::Vector3d v_WCog = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_WCog = Eigen::Vector3d::Zero();  // x, y: w_k^2 (c - p) (4-5); z: from c_z(t)
  double yaw_WPelvis_rad = 0.0;  // pelvis / torso heading target: mean heading of the feet, unwrapped
  // Heel-up pitch of each sole about its toe line (left, right), HeelLiftOptions: > 0 for a
  // foot lifting its heel at the end of a DSP or early in its swing; in a DSP only its toe line
  // supports.
  std::array<double, 2> heel_lift_rad{0.0, 0.0};

  const Pose& sole(Side s) const { return s == Side::Left ? X_WLeftSole : X_WRightSole; }
};

struct GaitTrajectory {
  double dt_s = 0.005;
  std::vector<GaitSample> samples;   // k = 0..N, t = k dt, covering the whole schedule
  SupportSchedule schedule;
  Footholds footholds;               // sole poses after each step (footholds[0]: initial)
  double duration() const { return samples.empty() ? 0.0 : samples.back().t_s; }
};

struct GaitOptions {
  lqsi::LqsiParams lqsi;          // dt_s here is the sample time of the trajectory
  double end_padding_s = 1.9;     // reference held at its end beyond the walk (preview + settle)
  SwingOptions swing;
  HeelLiftOptions heel_lift;
  CogHeightOptions cog_height;
  ZmpShiftOptions zmp_shift;      // ZMP kept back before a far-trailing lift-off (zmp_reference_builder.hpp)
};

class GaitGenerator {
 public:
  explicit GaitGenerator(GaitLimits limits, GaitOptions options = {});

  // Validates the plan (PlanError naming the step on failure, before any solving) and generates
  // the trajectory on the plan's terrain (FootstepPlan::terrain).
  GaitTrajectory generate(const FootstepPlan& plan) const;

  const GaitLimits& limits() const { return limits_; }
  const GaitOptions& options() const { return options_; }

 private:
  GaitLimits limits_;
  GaitOptions options_;
};

}  // namespace walk::gait
