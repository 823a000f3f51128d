#include "walk/server/plan_job.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "walk/cog_opt/optimised_plan.hpp"
#include "walk/gait/foot_pose.hpp"
#include "walk/gait/support_schedule.hpp"
#include "walk/scenario/envelope.hpp"
#include "walk/scenario/velocity_timed_gait.hpp"
#include "walk/server/gait_splice.hpp"
#include "walk/server/loop_clock.hpp"
#include "walk/server/requests.hpp"

namespace walk::server {
namespace {

gait::FootPlacement placementOf(const Pose& X) {
  return {X.p.x(), X.p.y(), X.p.z(), gait::headingOf(X.R)};
}

int landingSample(const gait::GaitTrajectory& g, int k) {
  int j = k;
  while (j + 1 < static_cast<int>(g.samples.size()) && g.samples[j].phase == gait::SupportPhase::ssp) ++j;
  return j;
}

}  // namespace

PlanResult runPlanJob(const PlanJob& job) {
  PlanResult r;
  r.id = job.id;
  r.kind = job.kind;
  r.arrival_s = job.arrival_s;
  r.k_splice = job.k_splice;
  r.posture_reference = job.posture_reference;
  try {
    std::array<gait::FootPlacement, 2> feet = job.standing_feet;
    if (job.running) {
      const auto& fh = footholdsAfterSample(*job.running, job.k_splice);
      feet = {placementOf(fh[0]), placementOf(fh[1])};
    }
    gait::GaitTrajectory tail;
    gait::FootstepPlan plan = job.plan;
    if (job.prepared && !job.running) {
      // The scenario's own walk, generated at the load.
    } else if (job.kind == PlanKind::stop) {
      if (!job.running) throw std::invalid_argument("stop: the robot is not walking");
      const gait::GaitTrajectory& g = *job.running;
      const gait::GaitSample& land = g.samples[static_cast<std::size_t>(landingSample(g, job.k_splice))];
      const auto& fh = footholdsAfterSample(g, job.k_splice);
      tail = standingTail(fh, land.p_WZmpRef, land.p_WCog.z(), land.yaw_WPelvis_rad, land.stance, g.dt_s,
                          job.stop_ramp_s, job.stop_ramp_s + job.stop_hold_s);
      plan.steps.clear();
    } else {
      if (job.kind == PlanKind::route) {
        scenario::RouteRequest rr;
        rr.feet = feet;
        rr.waypoints = job.route->waypoints;
        rr.limits = job.route->limits;
        rr.face_travel_min_m = job.route->face_travel_min_m;
        rr.timing = &plan.defaults;
        try {
          job.route_planner->plan(rr, plan.terrain, plan.steps);
        } catch (const scenario::RouteError& e) {
          throw std::invalid_argument(std::string("route: ") + e.what());
        }
        if (plan.steps.empty()) throw std::invalid_argument("route: the waypoints are where the robot stands (no footsteps)");
        if (plan.steps.size() > 1000)
          throw std::invalid_argument("route needs " + std::to_string(plan.steps.size()) +
                                      " footsteps, more than the limit of 1000");
      }
      if (job.kind == PlanKind::steps) {  // the robot's capability envelope (routes: the route planner)
        if (const auto v = scenario::envelopeViolation(job.generator->limits().envelope, feet, plan.steps, plan.terrain))
          throw std::invalid_argument("footsteps: outside the robot's capability envelope: " + v->message);
      }
      plan.initial_left = feet[0];
      plan.initial_right = feet[1];
      // At a splice the tail's initial DSP is the double support after the step in progress.
      if (job.running) plan.defaults.initial_dsp_s = std::max(0.3, plan.defaults.dsp_time_s);
      if (job.height_sweep) {
        const gait::SupportSchedule schedule(plan);
        plan.cog_height = scenario::heightSweepProfile(*job.height_sweep, schedule.intervals().front().t1_s,
                                                       schedule.intervals().back().t0_s,
                                                       0.5 * (feet[0].z_m + feet[1].z_m));
      }
      try {
        // COG-height mode 'optimised': a profile from the database (as ScenarioRun does).
        if (plan.cog_height.mode == gait::CogHeightMode::optimised) {
          if (plan.robot.empty()) plan.robot = job.generator->limits().robot;
          plan = cog_opt::resolveOptimisedHeight(plan, job.generator->limits());
        }
        if (!job.timing_check) {
          tail = job.generator->generate(plan);
          r.timing_check_due = true;
        } else {
          // Within the joint velocity limits: the steps in which a joint would be too fast are
          // slowed (velocity_timed_gait.hpp); where that cannot help the walk goes on as it is.
          scenario::VelocityTimedGait timed = scenario::velocityTimedGait(
              job.controller->model(), *job.generator, job.controller->options(), plan);
          r.time_scale = timed.time_scale;
          r.timing_note = timed.summary(job.controller->model());
          if (timed.steps_re_timed == 0) {
            r.unchanged = true;
            r.ok = true;
            r.gait_ready_s = r.ready_s = monotonicSeconds();
            return r;
          }
          plan = std::move(timed.plan);
          tail = std::move(timed.gait);
        }
      } catch (const gait::PlanError& e) {
        throw std::invalid_argument(std::string("footsteps rejected by the planner: ") + e.what());
      }
    }
    std::shared_ptr<const gait::GaitTrajectory> g;
    if (job.prepared && !job.running) {
      g = job.prepared;
    } else if (job.running) {
      SpliceResult s = spliceGait(*job.running, job.k_splice, tail, job.generator->options().lqsi);
      r.carried_step = s.carried_step;
      r.spliced = true;
      g = std::make_shared<gait::GaitTrajectory>(std::move(s.gait));
    } else {
      g = std::make_shared<gait::GaitTrajectory>(std::move(tail));
    }
    {
      // A spliced gait's steps are not plan.steps (the carried step comes first): the contexts
      // then take the moving foot from the footholds.
      gait::FootstepPlan steps_of_gait;
      if (!r.spliced) steps_of_gait.steps = plan.steps;
      r.contexts = std::make_shared<const scenario::StepContexts>(
          scenario::stepContexts(*g, steps_of_gait, plan.terrain, job.generator->limits()));
    }
    r.steps = std::move(plan.steps);
    r.gait_ready_s = monotonicSeconds();
    try {
      job.controller->start(*g, job.q_now, job.posture_reference);
    } catch (const std::invalid_argument& e) {
      throw std::invalid_argument(std::string("controller: ") + e.what());
    }
    r.gait = std::move(g);
    r.ready_s = monotonicSeconds();
    r.ok = true;
  } catch (const std::exception& e) {
    r.ok = false;
    r.error = e.what();
    r.ready_s = monotonicSeconds();
    if (r.gait_ready_s == 0.0) r.gait_ready_s = r.ready_s;
  }
  return r;
}

PlannerThread::PlannerThread()
    : fifo_priority_requested_(std::max(0, realtimeFifoPriority() - 1)), thread_([this] { run(); }) {}

PlannerThread::~PlannerThread() {
  stop_ = true;
  wake_.release();
  thread_.join();
}

bool PlannerThread::submit(PlanJob&& job) {
  if (!jobs_.push(std::move(job))) return false;
  wake_.release();
  return true;
}

bool PlannerThread::poll(PlanResult& out) { return results_.pop(out); }

void PlannerThread::run() {
  fifo_priority_ = setThreadFifoPriority(fifo_priority_requested_);
  PlanJob job;
  while (!stop_.load()) {
    wake_.acquire();
    while (jobs_.pop(job)) {
      PlanResult r = runPlanJob(job);
      job = PlanJob();  // drop the copies it holds (the terrain, the shared gaits)
      while (!results_.push(std::move(r)) && !stop_.load()) std::this_thread::yield();
    }
  }
}

}  // namespace walk::server
