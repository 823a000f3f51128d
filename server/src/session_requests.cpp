// Session: the request handlers (session.hpp): load, footsteps, route, terrain edit, pause,
// resume, abort, run. Each becomes an Intent for the plan state machine (session_plan.cpp) or is
// refused with a reason.
#include "walk/server/session.hpp"

#include "session_internal.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "walk/gait/foot_pose.hpp"
#include "walk/server/session_scenario.hpp"
#include "walk/server/validation.hpp"

namespace walk::server {

gait::FootstepPlanStep Session::stepFromRequest(const Footstep& f, const FootstepRequest& r) const {
  gait::FootstepPlanStep s;
  s.side = f.side == robot_side::kLeft ? Side::Left : Side::Right;
  const Eigen::Quaterniond q(f.quat_WSole_xyzw[3], f.quat_WSole_xyzw[0], f.quat_WSole_xyzw[1], f.quat_WSole_xyzw[2]);
  s.placement = {f.p_WSole.x(), f.p_WSole.y(), f.p_WSole.z(), gait::headingOf(q.normalized().toRotationMatrix())};
  if (f.swing_height_m > 0) s.swing_height_m = f.swing_height_m;
  const double ssp_default = r.default_swing_time_s > 0 ? r.default_swing_time_s
                                                        : request_defaults_.step_time_s - request_defaults_.dsp_time_s;
  const double dsp_default = r.default_transfer_time_s > 0 ? r.default_transfer_time_s : request_defaults_.dsp_time_s;
  if (f.swing_time_s > 0 || f.transfer_time_s > 0 || r.default_swing_time_s > 0 || r.default_transfer_time_s > 0) {
    const double ssp = f.swing_time_s > 0 ? f.swing_time_s : ssp_default;
    const double dsp = f.transfer_time_s > 0 ? f.transfer_time_s : dsp_default;
    s.step_time_s = ssp + dsp;
    s.dsp_time_s = dsp;
  }
  if (f.has_cog_height) s.cog_height_m = f.cog_height_m;
  return s;
}

// ---- requests ---------------------------------------------------------------------------------

HandlerResult Session::loadScenario(const LoadScenarioRequest& r) {
  scenario::Scenario s;
  try {
    s = r.reset ? scenario_
                : (r.name.empty() ? parseInlineScenario(r.yaml, model_.name, options_.scenarios_dir)
                                  : loadNamedScenario(options_.scenarios_dir, r.name, model_.name));
  } catch (const std::exception& e) {
    return HandlerResult::rejected(e.what());
  }
  try {
    build(s);
  } catch (const std::exception& e) {
    build(scenario_);  // the previous scenario again (it loaded before)
    return HandlerResult::rejected(e.what());
  }
  scenario_ = std::move(s);
  return HandlerResult::ok();
}

HandlerResult Session::footsteps(const FootstepRequest& r, double arrival_s, const ReplyTo& reply) {
  Intent it;
  it.kind = PlanKind::steps;
  it.arrival_s = arrival_s;
  it.reply = reply;
  it.defaults = request_defaults_;
  if (r.final_transfer_time_s > 0) it.defaults.final_dsp_s = r.final_transfer_time_s;
  it.cog_height = request_cog_height_;
  it.queue = r.execution_mode == execution_mode::kQueue && walking();
  for (const Footstep& f : r.steps) it.steps.push_back(stepFromRequest(f, r));
  return submit(std::move(it));
}

HandlerResult Session::route(const RouteRequest& r, double arrival_s, const ReplyTo& reply) {
  if (r.execution_mode == execution_mode::kQueue && walking())
    return HandlerResult::rejected("route: execution_mode 1 (queue) is not supported while walking; use 0 (override)");
  Intent it;
  it.kind = PlanKind::route;
  it.arrival_s = arrival_s;
  it.reply = reply;
  it.defaults = request_defaults_;
  it.cog_height = request_cog_height_;
  scenario::Route route;
  for (const Waypoint& w : r.waypoints) route.waypoints.push_back({w.x_m, w.y_m, w.yaw_rad});
  if (r.step_length_m > 0) route.limits.step_length_m = r.step_length_m;
  it.route = std::move(route);
  return submit(std::move(it));
}

bool Session::touchesPath(const terrain::Terrain& before, const terrain::Terrain& after) const {
  if (!walk_ || !walk_->gait) return false;
  const auto& g = *walk_->gait;
  const int k = std::clamp(controllers_[active_]->cycle(), 0, static_cast<int>(g.samples.size()) - 1);
  const int first = std::max(0, g.samples[k].step + 1);
  const double half_length = 0.5 * limits_.footLength();
  auto changed = [&](const Eigen::Vector3d& p) {
    return std::abs(after.groundHeight(p.x(), p.y()) - before.groundHeight(p.x(), p.y())) > 1e-3;
  };
  for (int j = first; j < walk_->stepCount() && j + 1 < static_cast<int>(g.footholds.size()); ++j) {
    const int side = index(walk_->steps[j].side);
    const Pose& from = g.footholds[j][side];
    const Pose& to = g.footholds[j + 1][side];
    for (int i = 0; i <= 8; ++i) {
      const Eigen::Vector3d p = from.p + (i / 8.0) * (to.p - from.p);
      const Eigen::Vector3d ahead = (i < 4 ? from.R : to.R).col(0) * half_length;
      if (changed(p) || changed(p + ahead) || changed(p - ahead)) return true;
    }
  }
  // The swept volume of the robot (overhead and sideways): an added, removed or changed object
  // whose footprint comes within the body's reach (a sole's length beyond the feet, the body's
  // half width from its collision geometry, arms included) of a remaining foothold or of the
  // feet's middle, between the soles and the top of the robot.
  std::vector<const terrain::TerrainObject*> edited;
  for (const auto& o : after.objects()) {
    const terrain::TerrainObject* b = before.find(o.id);
    if (!b || b->center_xy_m != o.center_xy_m || b->half_size_m != o.half_size_m || b->yaw_rad != o.yaw_rad ||
        b->bottom_z_m != o.bottom_z_m || b->top_z_m != o.top_z_m || b->top_slope != o.top_slope || b->type != o.type)
      edited.push_back(&o);
  }
  for (const auto& o : before.objects()) {
    const terrain::TerrainObject* a = after.find(o.id);
    if (!a || a->center_xy_m != o.center_xy_m || a->half_size_m != o.half_size_m || a->yaw_rad != o.yaw_rad ||
        a->bottom_z_m != o.bottom_z_m || a->top_z_m != o.top_z_m || a->top_slope != o.top_slope)
      edited.push_back(&o);
  }
  if (edited.empty()) return false;
  const double reach = std::max(0.5 * std::abs(limits_.p_PelvisLeftSole_xy.y() - limits_.p_PelvisRightSole_xy.y()) +
                                     limits_.footLength(),
                                 limits_.body_half_width_m) +
                       0.05;
  const double robot_top = limits_.max_cog_height_m + limits_.top_above_cog_m + 0.05;
  auto near = [&](const terrain::TerrainObject& o, const Eigen::Vector3d& p) {
    if (o.bottom_z_m > p.z() + robot_top || o.top_z_m + std::abs(o.top_slope) * o.half_size_m.x() < p.z() - 0.01)
      return false;
    const double c = std::cos(o.yaw_rad), s = std::sin(o.yaw_rad);
    const double dx = p.x() - o.center_xy_m.x(), dy = p.y() - o.center_xy_m.y();
    const double u = std::abs(c * dx + s * dy) - o.half_size_m.x(), v = std::abs(-s * dx + c * dy) - o.half_size_m.y();
    return std::hypot(std::max(u, 0.0), std::max(v, 0.0)) <= reach;
  };
  for (int j = first; j < static_cast<int>(g.footholds.size()); ++j) {
    const Eigen::Vector3d mid = 0.5 * (g.footholds[j][0].p + g.footholds[j][1].p);
    for (const terrain::TerrainObject* o : edited) {
      if (near(*o, g.footholds[j][0].p) || near(*o, g.footholds[j][1].p) || near(*o, mid)) return true;
    }
  }
  return false;
}

HandlerResult Session::terrainEdit(const TerrainEditRequest& r, double arrival_s) {
  const terrain::Terrain before = terrain();
  try {
    if (r.action == terrain_action::kAdd) {
      if (terrain().find(r.object_id)) return HandlerResult::rejected("object_id '" + r.object_id + "' already exists");
      terrain::TerrainObject o;
      if (r.object_type == terrain_type::kSlope) {
        o = terrain::TerrainObject::ramp(r.object_id, r.center_m.head<2>(), r.size_m.x(), r.size_m.y(), r.height_start_m,
                                         r.height_end_m, r.yaw_rad);
      } else {
        o = terrain::TerrainObject::box(r.object_id, r.center_m, r.size_m, r.yaw_rad,
                                        r.object_type == terrain_type::kOverhead ? terrain::ObjectType::overhead
                                                                                 : terrain::ObjectType::box);
      }
      rig_->sim.world().addTerrainObject(terrain().rested(o));  // on the ground or an object unless it floats
    } else if (r.action == terrain_action::kMove) {
      if (!terrain().find(r.object_id)) return HandlerResult::rejected("object_id '" + r.object_id + "' is not a terrain object");
      // As a user means it: a resting box raised by dz gets its top dz higher, its bottom stays.
      const terrain::TerrainObject old = *terrain().find(r.object_id);
      const terrain::TerrainObject moved = terrain().moved(r.object_id, r.delta_m, r.delta_yaw_rad);
      if (auto e = checkObjectInWorld(moved, options_.world_bound_m, options_.world_bound_z_m))
        return HandlerResult::rejected("move: " + *e);
      rig_->sim.world().removeTerrainObject(r.object_id);
      try {
        rig_->sim.world().addTerrainObject(moved);
      } catch (...) {
        rig_->sim.world().addTerrainObject(old);
        throw;
      }
    } else {
      if (!terrain().find(r.object_id)) return HandlerResult::rejected("object_id '" + r.object_id + "' is not a terrain object");
      rig_->sim.world().removeTerrainObject(r.object_id);
    }
  } catch (const std::exception& e) {
    return HandlerResult::rejected(e.what());
  }
  ++info_.revision;
  info_.terrain = terrain();
  scenario_changed_ = true;
  if (walking() && walk_->kind != PlanKind::stop && touchesPath(before, terrain())) {
    Intent it;
    it.arrival_s = arrival_s;
    it.terrain_replan = true;
    it.defaults = walk_->defaults;
    it.cog_height = walk_->cog_height;
    if (walk_->route) {
      it.kind = PlanKind::route;
      it.route = remainingRoute();
    } else {
      // The remaining footholds on the edited terrain.
      it.kind = PlanKind::steps;
      it.steps = remainingSteps(controllers_[active_]->cycle());
      for (auto& s : it.steps) s.placement.z_m = terrain().groundHeight(s.placement.x_m, s.placement.y_m);
      it.queue = false;
    }
    const HandlerResult h = submit(std::move(it));
    (void)h;  // the edit is applied either way; a failed re-plan is reported on the walking status
  }
  return HandlerResult::ok();
}

// A stop plan from the current walk (its timing and COG height): pause (back to double support,
// resumable) or abort (the queue cleared).
HandlerResult Session::submitStop(bool abort, double arrival_s) {
  Intent it;
  it.kind = PlanKind::stop;
  it.abort = abort;
  it.arrival_s = arrival_s;
  it.defaults = walk_->defaults;
  it.cog_height = walk_->cog_height;
  const HandlerResult h = submit(std::move(it));
  return h.deferred ? HandlerResult::ok() : h;
}

HandlerResult Session::pause(double arrival_s) {
  if (rig_->sim.fallen()) return HandlerResult::rejected("the robot has fallen: nothing to pause");
  if (paused_) return HandlerResult::rejected("pause: already paused");
  if (!walking()) return HandlerResult::rejected("pause: the robot is not walking");
  if (walk_->kind == PlanKind::stop) return HandlerResult::rejected("pause: the robot is already stopping");
  return submitStop(false, arrival_s);
}

HandlerResult Session::resume(double arrival_s, const ReplyTo& reply) {
  if (rig_->sim.fallen()) return HandlerResult::rejected("the robot has fallen: a plan never resumes after a fall");
  const bool stopping = walking() && walk_->kind == PlanKind::stop && !walk_->abort;
  if (!paused_ && !stopping) return HandlerResult::rejected("resume: the robot is not paused");
  Intent it;
  it.arrival_s = arrival_s;
  it.reply = reply;
  it.defaults = walk_ ? walk_->defaults : request_defaults_;
  it.cog_height = walk_ ? walk_->cog_height : request_cog_height_;
  if (paused_route_) {
    it.kind = PlanKind::route;
    it.route = remainingRoute();
    if (!it.route) it.route = paused_route_;
  } else {
    it.kind = PlanKind::steps;
    it.steps = paused_steps_;
  }
  if (it.kind == PlanKind::steps && it.steps.empty()) {
    paused_ = false;
    emitWalking(walking_status::kResumed, walk_ ? (walk_->origin_id != 0 ? walk_->origin_id : walk_->id) : 0, 0.0,
                "resumed: no steps were left");
    return HandlerResult::ok();
  }
  const std::uint64_t id = walk_ ? (walk_->origin_id != 0 ? walk_->origin_id : walk_->id) : 0;
  HandlerResult h = submit(std::move(it));
  if (!h.reason) emitWalking(walking_status::kResumed, id, 0.0, "resumed: the remaining steps are planned");
  return h;
}

HandlerResult Session::abort(double arrival_s) {
  if (pending_) {
    replyTo(pending_->reply, std::string("aborted before it was planned"));
    pending_.reset();
  }
  if (inPlanning() && plan_->kind != PlanKind::stop && plan_->cancelled.empty()) plan_->cancelled = "aborted while it was planned";
  paused_steps_.clear();
  paused_route_.reset();
  if (paused_) {
    paused_ = false;
    emitWalking(walking_status::kAborted, walk_ ? walk_->id : 0, 0.0, "aborted in double support; queue cleared");
    return HandlerResult::ok();
  }
  if (!walking() || (walk_->kind == PlanKind::stop && walk_->abort)) return HandlerResult::ok();
  if (walk_->kind == PlanKind::stop) {  // a pause in progress becomes an abort
    walk_->abort = true;
    return HandlerResult::ok();
  }
  return submitStop(true, arrival_s);
}

Session::Intent Session::walkIntent() const {
  const scenario::Scenario& s = scenario_;
  Intent it;
  it.from_scenario_start = true;
  if (s.route) {
    it.kind = PlanKind::route;
    it.route = s.route;
    it.defaults = s.timing ? *s.timing : request_defaults_;
    it.cog_height = s.cog_height ? *s.cog_height : request_cog_height_;
  } else {
    it.kind = PlanKind::steps;
    it.steps = s.plan->steps;
    it.defaults = s.plan->defaults;
    it.cog_height = s.plan->cog_height;
  }
  it.height_sweep = s.height_sweep;
  return it;
}

HandlerResult Session::run(double arrival_s, const ReplyTo& reply) {
  if (rig_->sim.fallen()) return HandlerResult::rejected("the robot has fallen: reset or load a scenario first");
  if (!scenario_.plan && !scenario_.route)
    return HandlerResult::rejected("run: scenario '" + scenario_.name + "' has no plan or route");
  if (walking()) return HandlerResult::rejected("run: the robot is walking; abort first");
  if (!scenario_walk_error_.empty() && !walked_since_load_) return HandlerResult::rejected("run: " + scenario_walk_error_);
  if (!walked_since_load_ && cycle_ != load_cycle_ && robot_resettable_) {
    // The scenario's walk starts from the scenario's start state, as ScenarioRun starts it: the
    // robot stood (servos only) since the load for as many cycles as the request took to come,
    // and the closed-loop walk depends on that state (small_stairs: it fell after 1..400 cycles of
    // standing in 8 of 10 trials), so the scenario is set up again (a reset) and walked from there.
    try {
      build(scenario_);
    } catch (const std::exception& e) {
      return HandlerResult::rejected(std::string("run: the scenario does not set up again: ") + e.what());
    }
  }
  Intent it = walkIntent();
  it.arrival_s = arrival_s;
  it.reply = reply;
  return submit(std::move(it));
}

}  // namespace walk::server
