// The closed loop's walks within the joint velocity limits: before a walk is started (ScenarioRun,
// the server's scenario load and its plan jobs) the gait is planned through
// gait::planWithinJointVelocityLimits with the IK the controller's planned motion solves
// (control::plannedMotionOptions), so a step in which a joint would move faster than its URDF
// velocity limit is walked slower, or the walk is refused naming the joint and the sample
// (docs/ROBOTS.md, "Joint velocity limits").
#pragma once

#include <string>
#include <vector>

#include "walk/control/walking_controller.hpp"
#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/velocity_time_scaling.hpp"
#include "walk/model/model.hpp"

namespace walk::scenario {

struct VelocityTimedGaitOptions {
  // The joint speeds are measured on every stride-th gait sample (the IK solved there only, warm
  // started from the sample before): the speed over stride x dt, 20 ms at the 5 ms control period.
  // A one-sample jump of the IK solution is not a fast gait; the closed loop's IK does not follow
  // one either (it re-solves every cycle from the measured posture's command).
  int stride_samples = 4;
  // counted_joints empty: the leg joints (gait::legJointIndices).
  gait::VelocityTimeScalingOptions scaling;
  // Measure once and walk as requested: a joint over its limit is named in the note, not
  // re-timed or refused (a scenario's `joint_velocity_limits: report`).
  bool report_only = false;
  // Where re-timing cannot bring the leg joints within their limits (beyond max_time_scale, or the
  // re-timed walk's IK fails): true throws the refusal (PlanError naming the joint); false (the
  // closed loop's default) walks the request as it is and names the joint in the note.
  bool refuse = false;
};

struct VelocityTimedGait {
  gait::FootstepPlan plan;   // as walked (re-timed when time_scale > 1)
  gait::GaitTrajectory gait; // the full-rate gait of plan
  std::vector<double> phase_scale;  // per phase (initial DSP, each step, final DSP), 1: as requested
  double time_scale = 1.0;          // the walk's duration over the requested one
  int steps_re_timed = 0;
  int passes = 0;                   // gaits planned
  gait::JointSpeedPeak peak;        // of the walk returned (sample: of the full-rate gait)
  // False when the IK of the check failed at the requested timing: the walk is as requested and
  // its joint speeds were not measured (note says where the IK failed).
  bool measured = false;
  std::string note;
  // "" when not re-timed; else "steps 0, 3 x1.06-1.10: the walk x1.012 (r_knee_pitch 6.71 rad/s, limit 7.00)".
  std::string summary(const Model& model) const;
};

// Generates the gait of `plan` with `generator` and keeps its joints within their velocity limits
// as planWithinJointVelocityLimits does, with the controller's planned-motion IK for this walk
// (plannedMotionOptions(model, gait, controller_options)). With options.refuse, throws
// gait::PlanError (step -1) when a joint cannot be kept within its limit ("joint velocity limit: joint 'l_knee_pitch' at sample 551
// (t = 2.755 s): 17.07 rad/s, limit 7.00 rad/s ...; keeping it would slow step 3 by 3.20x, beyond
// the allowed 3.00x"); PlanError of the generator is passed on.
VelocityTimedGait velocityTimedGait(const Model& model, const gait::GaitGenerator& generator,
                                    const control::ControllerOptions& controller_options,
                                    const gait::FootstepPlan& plan, const VelocityTimedGaitOptions& options = {});

}  // namespace walk::scenario
