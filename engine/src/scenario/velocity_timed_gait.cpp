// The closed loop's walks within the joint velocity limits (velocity_timed_gait.hpp).
#include "walk/scenario/velocity_timed_gait.hpp"

#include <algorithm>
#include <cstdio>
#include <optional>

#include "walk/gait/walk_planner.hpp"

namespace walk::scenario {

namespace {

// Every stride-th sample of the gait (k = 0, stride, 2 stride, ...), dt = stride x the gait's.
gait::GaitTrajectory everyStrideSample(const gait::GaitTrajectory& g, std::size_t stride) {
  gait::GaitTrajectory d;
  d.dt_s = g.dt_s * static_cast<double>(stride);
  d.samples.reserve(g.samples.size() / stride + 1);
  for (std::size_t k = 0; k < g.samples.size(); k += stride) d.samples.push_back(g.samples[k]);
  return d;
}

}  // namespace

std::string VelocityTimedGait::summary(const Model& model) const {
  if (!note.empty()) return note;
  if (steps_re_timed == 0) return "";
  std::string which;
  double lo = 0.0, hi = 0.0;
  for (std::size_t p = 0; p < phase_scale.size(); ++p) {
    if (!(phase_scale[p] > 1.0)) continue;
    const std::string name = p == 0 ? "initial DSP" : p + 1 == phase_scale.size() ? "final DSP" : std::to_string(p - 1);
    which += (which.empty() ? "" : ", ") + name;
    lo = lo == 0.0 ? phase_scale[p] : std::min(lo, phase_scale[p]);
    hi = std::max(hi, phase_scale[p]);
  }
  char buf[160];
  if (hi - lo < 0.005) std::snprintf(buf, sizeof buf, " x%.2f", hi);
  else std::snprintf(buf, sizeof buf, " x%.2f-%.2f", lo, hi);
  char tail[240];
  std::snprintf(tail, sizeof tail, ": the walk x%.3f (fastest: %s)", time_scale, peak.describe(model).c_str());
  return "re-timed for the joint velocity limits: steps " + which + buf + tail;
}

VelocityTimedGait velocityTimedGait(const Model& model, const gait::GaitGenerator& generator,
                                    const control::ControllerOptions& controller_options,
                                    const gait::FootstepPlan& plan, const VelocityTimedGaitOptions& options) {
  const std::size_t stride = static_cast<std::size_t>(std::max(1, options.stride_samples));
  std::optional<gait::WalkPlanner> planner;  // the planned motion's IK of this walk's footholds
  gait::GaitTrajectory last_full;            // the full-rate gait of make_walk's last plan
  const gait::MakeWalk make_walk = [&](const gait::FootstepPlan& timed) {
    last_full = generator.generate(timed);
    // The footholds (and so the L_z row's choice) do not change with the timing.
    if (!planner) planner.emplace(model, control::plannedMotionOptions(model, last_full, controller_options));
    gait::GaitTrajectory d = everyStrideSample(last_full, stride);
    gait::WalkPlan w = planner->plan(d);
    return std::make_pair(std::move(d), std::move(w));
  };
  gait::VelocityTimeScalingOptions scaling = options.scaling;
  scaling.sample_stride = stride;
  // The leg joints: the planned motion's upper body (waist, arms, neck) is the IK's null-space
  // choice, which jumps where the task stack changes (83 rad/s of an adult elbow in one 20 ms
  // sample of adult_first_sim, 53 rad/s of its waist yaw on the stairs): slowing the walk does
  // not change that, and the controller's IK, solved every cycle from its last command, does
  // not follow it.
  if (scaling.counted_joints.empty()) scaling.counted_joints = gait::legJointIndices(model);
  // A leg joint's one-sample jump (the IK's solution at a leg's reach over a step's edge: the small
  // robot's knee 21.8 rad/s over 20 ms on a 2 cm step up, 3 x its speed at the samples around it)
  // is the IK's, which the controller's IK does not follow either: not counted.
  if (scaling.jump_factor <= 0.0) scaling.jump_factor = 3.0;
  if (options.report_only) scaling.max_passes = 1;
  gait::VelocityTimedWalk timed = gait::planWithinJointVelocityLimits(model, plan, make_walk, scaling);

  VelocityTimedGait out;
  out.passes = timed.passes;
  // The walk as requested (not re-timed), with the note saying why.
  auto asRequested = [&](gait::GaitTrajectory g, bool measured, std::string note) {
    out.plan = plan;
    out.gait = std::move(g);
    out.phase_scale.assign(plan.steps.size() + 2, 1.0);
    if (measured) out.peak = timed.peak;
    out.measured = measured;
    out.note = std::move(note);
  };
  // The check's IK did not follow the requested walk: walk it as requested, unmeasured (the
  // controller's own IK solves each cycle from the robot's posture and may still follow it).
  if (!timed.walk.success && timed.passes == 1) {
    asRequested(std::move(last_full), false, "joint speeds not measured: the planned-motion IK failed at " + timed.walk.message);
    return out;
  }
  if (!timed.within_limits && options.report_only) {
    asRequested(std::move(last_full), true,
                "walked as requested (joint_velocity_limits: report), over a limit: " + timed.peak.describe(model));
    return out;
  }
  if (!timed.within_limits && options.refuse) throw gait::PlanError(-1, "joint velocity limit: " + timed.message);
  // Re-timing did not bring the leg joints within their limits (a phase would be slowed beyond
  // max_time_scale, or the re-timed walk's check IK did not follow it): such a peak is the IK's
  // jump at a leg's reach rather than a fast gait (the small robot's knee 12-22 rad/s over 20 ms
  // at 2-3 cm edges and 12-degree ramps, walks that pass in Bullet), so the walk is walked as
  // requested and the joint named.
  if (!timed.within_limits) {
    asRequested(generator.generate(plan), true,
                "walked as requested, not re-timed: " + (timed.message.empty() ? timed.peak.describe(model) : timed.message));
    return out;
  }
  out.plan = std::move(timed.plan);
  out.gait = std::move(last_full);
  out.phase_scale = std::move(timed.phase_scale);
  out.time_scale = timed.time_scale;
  out.steps_re_timed = timed.steps_re_timed;
  out.peak = timed.peak;
  out.measured = true;
  return out;
}

}  // namespace walk::scenario
