// Session: the plan state machine (session.hpp, docs/SERVER.md "Plan states").
#include "walk/server/session.hpp"

#include "session_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace walk::server {

// The plan states and their transitions (docs/SERVER.md "Plan states"); every change of
// plan_state_ goes through here.
//   idle     -> waiting   dispatch(): the take-over is more than the lead away (real time)
//   idle     -> planning  dispatch(): the job is made and run (lockstep) or on the planner thread
//   waiting  -> planning  beginCycle(): the running controller has reached the dispatch cycle
//                         (-> waiting again when the take-over has moved further away)
//   planning -> ready     take(): the plan is good; it waits for its take-over sample
//   planning -> idle      take(): rejected, cancelled, over the budget; the planner queue is full
//   planning -> waiting | planning   take(): the walk changed while it was planned (again, <= 4 tries)
//   ready    -> idle      handOver(): the controllers swap, the walk starts; or it failed
//   ready    -> waiting | planning   handOver(): the walk ended or changed, the sample was missed
//                                    (again, <= 4 tries); lockstep: a newer request replaces it
//   any      -> idle      build(): a scenario is (re)loaded
const char* Session::planStateName(PlanState state) {
  switch (state) {
    case PlanState::idle: return "idle";
    case PlanState::waiting: return "waiting";
    case PlanState::planning: return "planning";
    case PlanState::ready: return "ready";
  }
  return "?";
}

void Session::enter(PlanState to) {
  const PlanState from = plan_state_;
  bool allowed = to == PlanState::idle;  // from any state (build, take, handOver)
  switch (from) {
    case PlanState::idle: allowed = allowed || to == PlanState::waiting || to == PlanState::planning; break;
    case PlanState::waiting: allowed = allowed || to == PlanState::planning || to == PlanState::waiting; break;
    case PlanState::planning: allowed = true; break;
    case PlanState::ready: allowed = allowed || to == PlanState::waiting || to == PlanState::planning; break;
  }
  if (!allowed)
    throw std::logic_error(std::string("session: plan state ") + planStateName(from) + " -> " + planStateName(to) + " is not a transition");
  plan_state_ = to;
}

HandlerResult Session::submit(Intent intent) {
  if (rig_->sim.fallen()) return HandlerResult::rejected("the robot has fallen: reset or load a scenario first");
  // A stop is let through a following safe stop: it is how the walk ends (session_safe_stop.cpp).
  const hw::RobotInterface& robot = rig_->robot();
  if (robot.safeStopped() && !(intent.kind == PlanKind::stop && robot.safeStopFollowing()))
    return HandlerResult::rejected("the motors are in a safe stop: " + robot.alarmText());
  if (!planner_) {
    // Lockstep: plan now (a plan still waiting for its take-over is replaced); the reply carries the verdict.
    ready_.reset();
    plan_ = std::move(intent);
    if (!dispatch()) return HandlerResult::rejected("the plan could not be dispatched");
    return {sync_error_, false};
  }
  if (pending_) replyTo(pending_->reply, std::string("superseded by a newer request before it was planned"));
  // A joint velocity check under way gives way to any request (a stop too); the new walk is checked in turn.
  if (inPlanning() && plan_->timing_check && plan_->cancelled.empty()) plan_->cancelled = "superseded by a request";
  // A newer walk (not queued) preempts the plan waiting or planned: its result is dropped when it comes.
  if (inPlanning() && intent.kind != PlanKind::stop && !intent.queue && plan_->kind != PlanKind::stop && plan_->cancelled.empty())
    plan_->cancelled = "superseded by a newer request while it was planned";
  pending_ = std::move(intent);
  if (plan_state_ == PlanState::idle) {
    plan_ = std::move(*pending_);
    pending_.reset();
    dispatch();
  }
  return {std::nullopt, true};
}

// The current intent planned again (the walk changed, the take-over was missed): its reply went
// out with the first verdict.
void Session::planAgain(Intent it) {
  ready_.reset();
  it.reply.valid = false;
  ++it.attempts;
  plan_ = std::move(it);
  dispatch();
}

bool Session::dispatch() {
  Intent& it = *plan_;
  Rig& rig = *rig_;
  PlanJob job;
  job.id = next_plan_id_++;
  job.kind = it.kind;
  job.arrival_s = it.arrival_s;
  const double T = options_.control_period_s;
  int lead = 0;
  if (walking()) {
    const control::WalkingController& c = *controllers_[active_];
    const int n = static_cast<int>(walk_->gait->samples.size());
    if (planner_) lead = static_cast<int>(std::ceil(options_.replan_lead_s * (1 << std::min(it.attempts, 4)) / T));
    // The take-over is at a double support: the landing of the step in progress (the new gait's
    // tail starts standing on the footholds after it, gait_splice.hpp).
    const auto& g = *walk_->gait;
    int k = std::min(c.cycle() + lead, n - 2);
    while (k < n - 2 && g.samples[static_cast<std::size_t>(k)].phase == gait::SupportPhase::ssp) ++k;
    if (planner_ && k - c.cycle() > lead + 1) {
      // Dispatched `lead` cycles before the take-over, so that the posture predicted for it is near.
      it.wait_until_cycle = k - lead;
      enter(PlanState::waiting);
      return true;
    }
    job.running = walk_->gait;
    job.k_splice = k;
    lead = job.k_splice - c.cycle();
    it.dispatch_cycle = c.cycle();
    if (it.queue) {
      std::vector<gait::FootstepPlanStep> steps = remainingSteps(job.k_splice);
      steps.insert(steps.end(), it.steps.begin(), it.steps.end());
      it.steps = std::move(steps);
      it.queue = false;
    }
    if (it.kind == PlanKind::stop) it.steps = remainingSteps(job.k_splice);  // kept by a pause
  } else {
    job.standing_feet = it.from_scenario_start && !walked_since_load_ ? start_feet_ : standingFeet();
    if (it.from_scenario_start && !walked_since_load_) job.prepared = scenario_gait_;
  }
  it.base = job.running;
  job.plan.robot = planner_model_->name;
  job.plan.defaults = it.defaults;
  job.plan.cog_height = it.cog_height;
  job.plan.terrain = rig.sim.world().terrain();
  if (it.kind == PlanKind::steps) job.plan.steps = it.steps;
  if (job.prepared) job.plan.steps = scenario_steps_;
  job.route = it.route;
  job.height_sweep = it.height_sweep;
  job.stop_ramp_s = std::max(0.3, it.defaults.dsp_time_s);
  job.q_now = rig.command.q_target + (lead * T) * rig.command.q_dot_target;
  job.controller = controllers_[1 - active_].get();
  job.generator = generator_.get();
  job.route_planner = route_planner_.get();
  job.timing_check = it.timing_check;
  job.posture_reference = !job.prepared;
  enter(PlanState::planning);
  if (!planner_) {
    sync_error_ = take(runPlanJob(job));
    handOver();
    return true;
  }
  if (!planner_->submit(std::move(job))) {
    replyTo(it.reply, std::string("server busy: the planner queue is full, send it again"));
    plan_.reset();
    enter(PlanState::idle);
    return false;
  }
  return true;
}

std::optional<std::string> Session::take(PlanResult&& r) {
  Intent it = std::move(*plan_);
  plan_.reset();
  std::optional<std::string> reason;
  if (rig_->sim.fallen()) {
    reason = "the robot has fallen: reset or load a scenario first";
  } else if (!it.cancelled.empty()) {
    reason = it.cancelled;
  } else if (r.ok && r.ready_s - r.arrival_s > kPlanBudget_s) {
    char text[160];
    std::snprintf(text, sizeof text, "the plan took %.2f s from the request, more than the planning budget of %.1f s",
                  r.ready_s - r.arrival_s, kPlanBudget_s);
    reason = text;
  } else if (!r.ok) {
    reason = r.error;
    if (it.terrain_replan) {
      emitWalking(walking_status::kFailed, walk_ ? walk_->id : 0, 0.0,
                  "terrain edit: re-plan failed, stopping in double support: " + r.error);
      stop_after_failed_replan_ = true;  // the old plan runs into the edited terrain: abort it
    }
  } else if (r.unchanged) {
    timing_note_ = std::move(r.timing_note);  // the checked walk stays as it is
  } else if (r.spliced && (!walking() || walk_->gait != it.base)) {
    // The walk changed while this was planned: plan again from the current state.
    if (it.attempts + 1 > 4) {
      reason = "re-plan failed: the walk kept changing while it was planned";
    } else {
      ++it.attempts;
      plan_ = std::move(it);
      dispatch();
      return std::nullopt;
    }
  } else {
    ready_ = std::move(r);
    plan_ = std::move(it);
    enter(PlanState::ready);
    if (planner_) replyTo(plan_->reply, std::nullopt);
    return std::nullopt;
  }
  if (planner_) replyTo(it.reply, reason);
  enter(PlanState::idle);
  return reason;
}

void Session::handOver() {
  if (plan_state_ != PlanState::ready) return;
  PlanResult& r = *ready_;
  if (r.spliced) {
    if (!walking() || walk_->gait != plan_->base) {
      // Walk ended or changed (the controller finished or failed) before the take-over.
      if (plan_->attempts + 1 <= 4 && !rig_->sim.fallen()) {
        planAgain(std::move(*plan_));
      } else {
        plan_.reset();
        ready_.reset();
        enter(PlanState::idle);
      }
      return;
    }
    const int k = controllers_[active_]->cycle();
    if (k < r.k_splice) return;  // not yet
    if (k > r.k_splice) {        // missed the take-over sample: plan again with more lead
      if (plan_->attempts + 1 <= 4) {
        planAgain(std::move(*plan_));
      } else {
        plan_.reset();
        ready_.reset();
        enter(PlanState::idle);
        emitWalking(walking_status::kFailed, walk_->id, 0.0, "re-plan missed its take-over sample 4 times");
      }
      return;
    }
  }
  Intent it = std::move(*plan_);
  plan_.reset();
  if (!planner_ && r.spliced && it.dispatch_cycle != r.k_splice) {
    // Lockstep: planned at the request, taking over at the landing; start the controller again
    // from the posture it takes over (between cycles, the clock waits).
    try {
      controllers_[1 - active_]->start(*r.gait, rig_->command.q_target, r.posture_reference);
    } catch (const std::exception& e) {
      emitWalking(walking_status::kFailed, walk_->id, 0.0, std::string("re-plan: controller: ") + e.what());
      ready_.reset();
      enter(PlanState::idle);
      return;
    }
  }
  active_ = 1 - active_;
  controller_started_ = true;
  auto w = std::make_unique<Walk>();
  // A walk re-timed by its joint velocity check stays the walk the user asked for: same plan id,
  // same kind (a route stays a route), status "replanned" only.
  const bool re_timed = it.timing_check && walk_;
  w->id = re_timed ? walk_->id : r.id;
  w->kind = re_timed ? walk_->kind : r.kind;
  w->abort = it.abort;
  w->gait = r.gait;
  w->contexts = r.contexts;
  w->steps = r.kind == PlanKind::stop ? std::vector<gait::FootstepPlanStep>{} : std::move(r.steps);
  if (r.carried_step >= 0 && walk_) {
    w->steps.insert(w->steps.begin(), walk_->steps.at(static_cast<std::size_t>(r.carried_step)));
    w->last_started = 0;
  }
  w->route = it.route;
  if (r.kind == PlanKind::stop && walk_) {
    w->route = walk_->route;
    w->origin_id = walk_->origin_id != 0 ? walk_->origin_id : walk_->id;
    w->origin_done = walk_->origin_id != 0 ? walk_->origin_done
                                           : (r.carried_step >= 0 ? r.carried_step : walk_->last_completed + 1);
    w->origin_total = walk_->origin_id != 0 ? walk_->origin_total : walk_->stepCount();
  }
  w->defaults = it.defaults;
  w->cog_height = it.cog_height;
  if (!r.spliced) zmp_error_ = {};
  walk_ = std::move(w);
  walked_since_load_ = true;
  last_gait_latency_s_ = r.gait_ready_s - r.arrival_s;
  last_plan_latency_s_ = r.ready_s - r.arrival_s;
  timing_check_due_ = r.timing_check_due && r.kind != PlanKind::stop;
  if (it.timing_check) timing_note_ = r.timing_note;
  char detail[400];
  std::snprintf(detail, sizeof detail, "plan ready %.2f ms after the request (gait %.2f ms, controller start %.2f ms)%s%s",
                1e3 * last_plan_latency_s_, 1e3 * last_gait_latency_s_, 1e3 * (r.ready_s - r.gait_ready_s),
                r.timing_note.empty() ? "" : "; ", r.timing_note.c_str());
  if (r.kind == PlanKind::stop) {
    if (!it.abort) {
      paused_steps_ = std::move(it.steps);
      paused_route_ = walk_->route;
    } else {
      paused_steps_.clear();
      paused_route_.reset();
    }
  } else {
    paused_ = false;
  }
  notePlan(r.spliced);
  if (r.spliced) {
    ++replans_;
    emitWalking(walking_status::kReplanned, walk_->id, last_plan_latency_s_, detail);
  }
  if (r.kind != PlanKind::stop && !re_timed) emitWalking(walking_status::kStarted, walk_->id, last_plan_latency_s_, detail);
  ready_.reset();
  enter(PlanState::idle);
}

void Session::notePlan(bool replanned) {
  PlanSnapshot& p = plan_snapshot_;
  ++p.revision;
  p.replanned = replanned;
  p.t0_s = time();
  p.sides.clear();
  if (walk_) {
    p.plan_id = walk_->id;
    p.kind = walk_->kind == PlanKind::route ? plan_kind::kRoute
                                            : (walk_->kind == PlanKind::stop ? plan_kind::kStop : plan_kind::kFootsteps);
    p.gait = walk_->gait;
    for (const auto& s : walk_->steps) p.sides.push_back(static_cast<std::uint8_t>(index(s.side)));
  } else {
    p.plan_id = 0;
    p.kind = plan_kind::kNone;
    p.gait.reset();
  }
  p.X_WSoleStanding = {solePose(Side::Left), solePose(Side::Right)};
  plan_changed_ = true;
}

void Session::beginCycle() {
  if (stop_after_failed_replan_ && !inPlanning()) {
    stop_after_failed_replan_ = false;
    abort(monotonicSeconds());
  }
  if (planner_) {
    if (plan_state_ == PlanState::waiting && (!walking() || controllers_[active_]->cycle() >= plan_->wait_until_cycle)) {
      dispatch();  // makes the job now
    }
    PlanResult r;
    while (plan_state_ == PlanState::planning && planner_->poll(r)) take(std::move(r));
    if (plan_state_ == PlanState::idle && pending_) {
      plan_ = std::move(*pending_);
      pending_.reset();
      dispatch();
    }
  }
  dispatchTimingCheck();
  handOver();
}

void Session::dispatchTimingCheck() {
  if (!timing_check_due_ || plan_state_ != PlanState::idle || pending_) return;
  timing_check_due_ = false;
  if (!walking() || walk_->kind == PlanKind::stop || rig_->sim.fallen() || rig_->robot().safeStopped()) return;
  Intent it;
  it.kind = PlanKind::steps;
  it.timing_check = true;
  it.queue = true;  // the steps: the walk's remaining steps at the take-over (dispatch)
  it.route = walk_->route;
  it.defaults = walk_->defaults;
  it.cog_height = walk_->cog_height;
  it.arrival_s = monotonicSeconds();
  plan_ = std::move(it);
  dispatch();
}

}  // namespace walk::server
