#pragma once
// Live re-planning without a jump: the gait that continues a running gait from one of its samples.
//
// spliceGait(old, k, tail): the samples of `old` from k to the landing of the step in progress
// (none when k is in a DSP) followed by `tail`, a gait that starts standing on the footholds after
// that step (a GaitGenerator gait of the remaining / new steps, or standingTail()). Times restart at
// 0; step indices are those of the spliced plan (the carried step in progress is step 0 and the
// tail's steps follow). The horizontal COG of the whole splice is re-planned by the LQSI (chapter 4,
// (4-36)) over its ZMP reference starting from old's state [c, c_dot, p] at k, so the COG, its
// velocity and the model ZMP are continuous at the splice and the LQSI ends at rest; the tail's COG
// height is offset to meet old's c_z at the junction, the offset blended away over blend_s with a
// quintic (c_z, its velocity and acceleration continuous).
#include <array>

#include "walk/gait/gait_generator.hpp"
#include "walk/lqsi/lqsi_controller.hpp"

namespace walk::server {

struct SpliceResult {
  gait::GaitTrajectory gait;
  int carried_step = -1;  // old's step carried over as the splice's step 0 (-1: k was in a DSP)
  int k_junction = 0;     // first sample of the tail in the splice
};

// The footholds (left, right) on which a splice's tail starts: those after the step in progress at k.
const std::array<Pose, 2>& footholdsAfterSample(const gait::GaitTrajectory& old, int k);

// Throws std::invalid_argument for k outside old's samples or a tail with another dt.
SpliceResult spliceGait(const gait::GaitTrajectory& old, int k, const gait::GaitTrajectory& tail,
                        const lqsi::LqsiParams& lqsi, double blend_s = 0.5, double end_padding_s = 1.9);

// A tail with no steps: double support on `feet` for duration_s (>= 3 samples), the ZMP reference
// moving with a quintic over ramp_s from p_WZmpStart to the middle of the soles, c_z held at
// cog_z_m, the pelvis heading held. step = 0 in every sample (the final DSP of a plan of 0 steps).
gait::GaitTrajectory standingTail(const std::array<Pose, 2>& feet, const Eigen::Vector3d& p_WZmpStart, double cog_z_m,
                                  double yaw_WPelvis_rad, Side stance, double dt_s, double ramp_s, double duration_s);

}  // namespace walk::server
