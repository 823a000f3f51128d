// Joint velocity limits by re-timing the walk: the offline walk (gait -> WalkPlanner's IK) is
// checked against every joint's URDF velocity limit; the steps in which a joint moves faster are
// slowed down (that step's SSP and DSP multiplied by a factor, the other steps unchanged) and the
// walk is planned again, until every joint keeps its limit or a step would be slowed beyond the
// largest allowed factor, and then the plan is refused naming the joint and the sample
// (docs/ROBOTS.md, "Joint velocity limits").
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/walk_planner.hpp"
#include "walk/model/model.hpp"

namespace walk::gait {

// The fastest joint of a joint trajectory relative to its velocity limit:
// |q_k - q_{k-1}| / (t_k - t_{k-1}) / limit, the largest over the samples and the joints that have
// a rated limit (joints without a limit or with a placeholder limit, velocityLooksLikePlaceholder,
// are not counted).
struct JointSpeedPeak {
  double ratio = 0.0;          // speed / limit; above 1 the joint is too fast
  int q_index = -1;            // -1: no joint with a rated limit moved
  std::size_t sample = 0;
  double t_s = 0.0;
  double speed_rad_s = 0.0;
  double limit_rad_s = 0.0;
  // "joint 'r_knee_pitch' at sample 213 (t = 1.065 s): 7.30 rad/s, limit 7.00 rad/s"
  std::string describe(const Model& model) const;
};

// counted: the q indices measured (empty: every joint).
JointSpeedPeak jointSpeedPeak(const Model& model, const WalkPlan& walk, const std::vector<int>& counted = {});

// The q indices of the twelve leg joints (the joints whose speed the gait's timing sets).
std::vector<int> legJointIndices(const Model& model);

// The plan with every duration multiplied by factor (> 1 slows it down): step and DSP times (the
// defaults and each step's own), the initial and final DSP, the COG-height smoothing and the COG
// profile's knot times. Footholds, swing heights and the terrain are unchanged. Throws
// std::invalid_argument for a factor that is not finite and positive.
FootstepPlan timeScaledPlan(const FootstepPlan& plan, double factor);

// The plan with the durations of each phase multiplied by its own factor: phase_scale[0] the
// initial DSP, phase_scale[i + 1] step i (its SSP and the DSP after it, with the plan's defaults
// filled in), phase_scale[steps + 1] the final DSP; steps + 2 factors, each finite and positive.
// A COG height given as a time profile cannot follow per-step changes: its knots are scaled by
// the largest factor and so is every phase. Throws std::invalid_argument for a bad factor list.
FootstepPlan phaseScaledPlan(const FootstepPlan& plan, const std::vector<double>& phase_scale);

struct VelocityTimeScalingOptions {
  // Each re-timing aims the fastest joint of a step at this fraction of its limit (a margin for
  // the IK's changed solution at the new timing).
  double target_ratio = 0.97;
  // The slowest a step may become relative to the request; beyond it the plan is refused.
  double max_time_scale = 3.0;
  int max_passes = 6;  // plans made at most (the first at the requested timing)
  // make_walk's walk holds every sample_stride-th sample of the gait (a decimated check): the
  // sample numbers reported (JointSpeedPeak::sample, the messages) are multiplied by it.
  std::size_t sample_stride = 1;
  // The q indices measured (empty: every joint with a rated limit). The closed loop counts the leg
  // joints only (scenario::velocityTimedGait): their speeds follow the feet and the COG, so the
  // timing sets them; the upper body's are the IK's null-space choice.
  std::vector<int> counted_joints;
  // > 0: a joint's speed at a sample more than this many times its speed at both neighbouring
  // samples is a jump of the IK's solution (a leg at its reach over a step's edge), not a fast
  // gait: slowing the walk does not shrink it, so it is not counted (0: every sample counts).
  double jump_factor = 0.0;
};

struct VelocityTimedWalk {
  FootstepPlan plan;      // the plan as walked (re-timed when time_scale > 1)
  GaitTrajectory gait;
  WalkPlan walk;
  std::vector<double> phase_scale;  // per phase, as phaseScaledPlan (all 1: as requested)
  double time_scale = 1.0;          // the walk's duration over the requested walk's duration
  int steps_re_timed = 0;           // steps (and initial / final DSP) slowed down
  int passes = 0;                   // plans made
  JointSpeedPeak peak;      // of the walk returned
  bool within_limits = false;
  // Empty when within_limits; otherwise why not: the joint and the sample, or the IK's failure.
  std::string message;
};

// Makes the gait and the joint trajectory of a plan (for example GaitGenerator::generate and
// WalkPlanner::plan, or the ZMP dynamics filter that runs both).
using MakeWalk = std::function<std::pair<GaitTrajectory, WalkPlan>(const FootstepPlan&)>;

// Plans the walk with make_walk; while a joint moves faster than its limit, multiplies the factor
// of each phase (GaitSample::step) in which a joint does so by that phase's peak ratio /
// target_ratio and plans again (at most max_passes plans, no phase slowed beyond max_time_scale).
// An IK failure stops it (within_limits false, the IK's message). PlanError from make_walk is
// passed on.
VelocityTimedWalk planWithinJointVelocityLimits(const Model& model, const FootstepPlan& plan,
                                                const MakeWalk& make_walk,
                                                const VelocityTimeScalingOptions& options = {});

}  // namespace walk::gait
