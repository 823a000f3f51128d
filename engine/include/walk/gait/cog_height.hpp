// The COG height c_z(t) given to the LQSI (section 4.5.2: "the input COG height is also
// changing with the height of the surface of the scene"). Three modes (CogHeightSpec):
//   constant  c_z = initial ground height + height_m for the whole walk;
//   terrain   per support phase a target  min(ground under the stance sole + nominal,
//             lowest overhead underside near the ZMP path (the phase and the DSPs on either
//             side, widened by body_radius_m) - top_above_cog - head_margin),
//             the initial / final standing targets over the middle of the feet. Targets change
//             with 9th-degree blends of duration max(smoothing_s, DSP): a rise starts at
//             touch-down (the weight moves onto the higher foot first), a descent ends at the
//             end of the DSP (the COG is low before the weight moves onto the lower foot);
//             Each SSP target is also capped so that both legs that support around it reach
//             their soles with the knee bent (leg_reach.hpp): the stance and trailing leg at
//             lift-off, the stance and landing leg at touch-down, the COG over the given
//             horizontal COG path at those instants (a first LQSI pass, GaitGenerator). On a
//             step-up the COG thus stays low until the weight is on the upper foot; on a
//             step-down it is low before the lower foot lands. A trailing foot that lifts its
//             heel before lift-off (heel_lift, HeelLiftOptions) is reached at its heel-lifted
//             sole origin (higher, slightly forward);
//   profile   the plan's (t, c_z) knots joined by 9th-degree blends (zero slope at each knot).
// Every blend is C^4, so the second difference of c_z that the LQSI uses (4-12) is smooth.
#pragma once

#include <functional>

#include "walk/gait/foot_pose.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/support_schedule.hpp"
#include "walk/gait/swing_trajectory.hpp"
#include "walk/lqsi/zmp_reference.hpp"

namespace walk::gait {

struct CogHeightOptions {
  double head_margin_m = 0.01;  // kept between the top of the robot and an overhead underside
  // Horizontal reach (in x and y) around the ZMP reference within which overhead objects count
  // for a support phase (the upper body's extent); <0: the hip width.
  double body_radius_m = -1.0;
  double sample_period_s = 0.05;  // how densely the ZMP path is sampled for overhead objects
  // Terrain mode, stairs down: the SSP of a step whose swing foot lifts off from a higher sole
  // than the stance sole (the trailing foot leaving the upper tread) takes its target over the
  // ground under that higher foot (+ the nominal), not over the stance sole; the reach cap then
  // usually decides it. The trailing leg keeps its flat-ground hip height above its sole (the
  // lower, stance leg stretches) and the descent to the lower tread comes after the lift-off.
  // Off by default (docs/FOOTSTEP_PLAN.md, "Small stairs: geometry").
  bool step_down_over_higher_foot = false;
  // Terrain mode: the reach cap's hip-to-sole bound as a fraction of the leg length (> 0);
  // <= 0: GaitLimits::max_hip_to_sole_m (GaitLimitFactors::max_leg_extension_fraction, 0.93).
  // Must stay below GaitLimitFactors::reject_leg_extension_fraction (0.97) to pass the check.
  double reach_cap_fraction = -1.0;
  // Terrain mode: an SSP whose target the landing leg's reach lowers (a step down) starts at the
  // target of its lift-off legs (stance and trailing) and descends to the landing-capped target
  // within the SSP, ending at touch-down (over max(smoothing_s, half the SSP)); off: the whole
  // SSP at the lower target, the descent in the DSP before it (both feet still on the upper tread).
  bool landing_descent_in_ssp = false;
};

// c_z(t) as a piecewise 9th-degree curve: value, first and second derivative.
class CogHeightTrajectory {
 public:
  explicit CogHeightTrajectory(double start_z_m) : curve_(Eigen::Vector3d(start_z_m, 0.0, 0.0)) {}
  double position(double t_s) const { return curve_.position(t_s).x(); }
  double velocity(double t_s) const { return curve_.velocity(t_s).x(); }
  double duration() const { return curve_.duration(); }
  // Builders (consecutive, like ZmpReference).
  void hold(double duration_s) { curve_.hold(duration_s); }
  void moveTo(double z_m, double duration_s) { curve_.moveTo(Eigen::Vector3d(z_m, 0.0, 0.0), duration_s); }
  double endValue() const { return curve_.endPoint().x(); }

 private:
  lqsi::ZmpReference curve_;
};

// Horizontal COG position at time t (e.g. from a first LQSI pass): the reach cap of the terrain
// mode evaluates the hips there. Empty: no reach cap.
using CogXyPath = std::function<Eigen::Vector2d(double t_s)>;

// Per-phase terrain targets (exposed for tests): targets[j] for schedule interval j (the SSP
// target for SSPs, the standing target for the initial and final DSP; NaN for other DSPs).
std::vector<double> terrainCogTargets(const FootstepPlan& plan, const SupportSchedule& schedule,
                                      const Footholds& footholds, const lqsi::ZmpReference& zmp,
                                      const GaitLimits& limits, const CogHeightOptions& options = {},
                                      const CogXyPath& cog_xy = {}, const HeelLiftOptions* heel_lift = nullptr);

// Builds c_z(t) over the schedule for the plan's mode. Throws PlanError when a terrain or
// profile target leaves c_z - p_z outside [min_cog_height_m, max_cog_height_m] (naming the step
// or the time), and in terrain mode when the reach cap would put the COG below the robot's
// minimum height (naming the step and the leg).
CogHeightTrajectory buildCogHeight(const FootstepPlan& plan, const SupportSchedule& schedule,
                                   const Footholds& footholds, const lqsi::ZmpReference& zmp,
                                   const GaitLimits& limits, const CogHeightOptions& options = {},
                                   const CogXyPath& cog_xy = {}, const HeelLiftOptions* heel_lift = nullptr);

}  // namespace walk::gait
