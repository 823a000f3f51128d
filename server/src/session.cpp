#include "walk/server/session.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "walk/gait/foot_pose.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/server/route_footsteps.hpp"
#include "walk/server/scenario_loader.hpp"
#include "walk/sim/standing_pose.hpp"

namespace walk::server {
namespace {

sim::WorldParams worldParams(double dt) {
  sim::WorldParams p;
  p.physics_dt_s = dt;
  return p;
}

gait::GaitOptions gaitOptions(double period) {
  gait::GaitOptions o;
  o.lqsi.dt_s = period;
  return o;
}


}  // namespace

// The simulated robot of one scenario.
struct Session::Rig {
  Rig(const Model& model, const SessionScenario& scenario, const sim::JointGains& gains, double period, double dt)
      : q0(sim::crouchedPosture(model)),
        placement(sim::standingPlacement(model, q0, scenario.start_xy_m,
                                         scenario.terrain.groundHeight(scenario.start_xy_m.x(), scenario.start_xy_m.y()))),
        world(model, scenario.terrain, worldParams(dt)),
        motors(world),
        sensors(world),
        fall(world, placement.pelvis_height_m),
        runner(world, motors, sensors, &fall, period),
        command(model.nq()),
        state(model.nq()),
        q_dot_zero(Eigen::VectorXd::Zero(model.nq())),
        prev_fault(static_cast<std::size_t>(model.nq()), 0u),
        last_alarm_t(static_cast<std::size_t>(model.nq()), -1e9) {
    world.setRobotState(q0, q_dot_zero, placement.X_WPelvis);
    command.q_target = q0;
    command.kp = gains.kp;
    command.kd = gains.kd;
    motors.write(command);
  }
  Eigen::VectorXd q0;
  sim::StandingPlacement placement;
  sim::World world;
  sim::SimulatedMotors motors;
  sim::Sensors sensors;
  sim::FallDetector fall;
  sim::SimRunner runner;
  hw::JointCommand command;
  hw::JointState state;
  Eigen::VectorXd q_dot_zero;
  std::vector<std::uint32_t> prev_fault;
  std::vector<double> last_alarm_t;
  bool fall_reported = false;
};

// A planned walk being played.
struct Session::ActivePlan {
  std::uint64_t id = 0;
  gait::FootstepPlan plan;
  gait::GaitTrajectory gait;
  gait::WalkPlan walk;
  std::size_t k = 0;
  int last_started = -1, last_completed = -1;
  Eigen::VectorXd q_from;  // blend start
  int blend_cycles = 0, blend_done = 0;
  double arrival_s = 0.0, latency_s = 0.0;
  bool replan = false;
  int stepCount() const { return static_cast<int>(plan.steps.size()); }
};

Session::Session(const SessionOptions& options, EventQueue& events)
    : options_(options),
      events_(events),
      model_(loadUrdf(robotUrdfPath(options.model))),
      limits_(gait::gaitLimitsFromModel(model_)),
      generator_(limits_, gaitOptions(options.control_period_s)),
      planner_(model_),
      gains_(sim::servoGains(model_)) {
  if (options_.scenarios_dir.empty()) options_.scenarios_dir = std::string(WALK_DATA_DIR) + "/scenarios";
  if (options_.scenario.empty()) {
    scenario_.name = "flat";
    scenario_.yaml = "terrain: []\n";
  } else {
    scenario_ = loadNamedScenario(options_.scenarios_dir, options_.scenario, model_.name);
  }
  build(scenario_);
}

Session::~Session() = default;

void Session::build(const SessionScenario& scenario) {
  rig_ = std::make_unique<Rig>(model_, scenario, gains_, options_.control_period_s, options_.physics_dt_s);
  active_.reset();
  pending_override_.reset();
  queued_plan_.reset();
  retired_.reset();
  pause_requested_ = paused_ = abort_requested_ = false;
  info_.name = scenario.name;
  info_.model = model_.name;
  info_.yaml = scenario.yaml;
  ++info_.revision;
  scenario_changed_ = true;
}

double Session::time() const { return rig_->world.time(); }
const terrain::Terrain& Session::terrain() const { return rig_->world.terrain(); }

std::uint8_t Session::mode() const {
  if (rig_->fall.fallen()) return robot_mode::kFallen;
  if (active_) return paused_ ? robot_mode::kPaused : robot_mode::kWalking;
  return robot_mode::kStanding;
}

int Session::stepsCompleted() const { return steps_completed_total_; }

Pose Session::solePose(Side side) const {
  const Leg& leg = model_.legs[index(side)];
  return rig_->world.bodyPose(leg.foot_body) * model_.frames[leg.sole_frame].X_BF;
}

void Session::emit(const Event& event) {
  if (Event* slot = events_.beginPush()) {
    *slot = event;
    events_.commitPush();
  }
}

void Session::emitWalking(std::uint8_t status, std::uint64_t plan_id, double latency_s, std::string_view detail) {
  Event e;
  e.type = Event::Type::walking;
  e.t_s = time();
  e.plan_id = plan_id;
  e.status = status;
  e.steps_completed = active_ ? active_->last_completed + 1 : 0;
  e.steps_total = active_ ? active_->stepCount() : 0;
  e.replan_latency_s = latency_s;
  e.text.set(detail);
  emit(e);
}

// ---- requests ---------------------------------------------------------------------------------

std::optional<std::string> Session::loadScenario(const LoadScenarioRequest& r) {
  try {
    if (r.reset) {
      build(scenario_);
      return std::nullopt;
    }
    SessionScenario s = r.name.empty() ? parseSessionScenario("", r.yaml, model_.name, options_.scenarios_dir)
                                       : loadNamedScenario(options_.scenarios_dir, r.name, model_.name);
    build(s);
    scenario_ = std::move(s);
    return std::nullopt;
  } catch (const std::exception& e) {
    return std::string(e.what());
  }
}

std::array<gait::FootPlacement, 2> Session::plannedStartFeet() const {
  std::array<gait::FootPlacement, 2> feet;
  if (active_) {
    // The footholds once the step in progress has landed.
    const std::size_t j = static_cast<std::size_t>(active_->last_started + 1);
    const auto& fh = active_->gait.footholds.at(std::min(j, active_->gait.footholds.size() - 1));
    for (int s = 0; s < 2; ++s)
      feet[s] = {fh[s].p.x(), fh[s].p.y(), fh[s].p.z(), gait::headingOf(fh[s].R)};
    return feet;
  }
  for (Side side : {Side::Left, Side::Right}) {
    const Pose X = solePose(side);
    feet[index(side)] = {X.p.x(), X.p.y(), terrain().groundHeight(X.p.x(), X.p.y(), X.p.z() + 0.01),
                         gait::headingOf(X.R)};
  }
  return feet;
}

gait::FootstepPlan Session::planFromRequest(const FootstepRequest& r) const {
  gait::FootstepPlan plan;
  plan.robot = model_.name;
  const double L = limits_.leg_length_m;
  const double ssp_default = r.default_swing_time_s > 0 ? r.default_swing_time_s : 0.4 * std::sqrt(L / 0.2);
  const double dsp_default = r.default_transfer_time_s > 0 ? r.default_transfer_time_s : 0.1 * std::sqrt(L / 0.2);
  plan.defaults.step_time_s = ssp_default + dsp_default;
  plan.defaults.dsp_time_s = dsp_default;
  plan.defaults.swing_height_m = 0.1 * L;
  if (r.final_transfer_time_s > 0) plan.defaults.final_dsp_s = r.final_transfer_time_s;
  plan.cog_height.mode = gait::CogHeightMode::terrain;
  plan.cog_height.height_m = 0.89 * limits_.zero_posture_cog_height_m;
  for (const Footstep& f : r.steps) {
    gait::FootstepPlanStep s;
    s.side = f.side == robot_side::kLeft ? Side::Left : Side::Right;
    const Eigen::Quaterniond q(f.quat_WSole_xyzw[3], f.quat_WSole_xyzw[0], f.quat_WSole_xyzw[1], f.quat_WSole_xyzw[2]);
    s.placement = {f.p_WSole.x(), f.p_WSole.y(), f.p_WSole.z(), gait::headingOf(q.normalized().toRotationMatrix())};
    if (f.swing_height_m > 0) s.swing_height_m = f.swing_height_m;
    if (f.swing_time_s > 0 || f.transfer_time_s > 0) {
      const double ssp = f.swing_time_s > 0 ? f.swing_time_s : ssp_default;
      const double dsp = f.transfer_time_s > 0 ? f.transfer_time_s : dsp_default;
      s.step_time_s = ssp + dsp;
      s.dsp_time_s = dsp;
    }
    if (f.has_cog_height) s.cog_height_m = f.cog_height_m;
    plan.steps.push_back(s);
  }
  return plan;
}

std::unique_ptr<Session::ActivePlan> Session::makePlan(const gait::FootstepPlan& plan_in, std::string& error) const {
  auto p = std::make_unique<ActivePlan>();
  p->plan = plan_in;
  p->plan.terrain = terrain();
  const auto feet = plannedStartFeet();
  p->plan.initial_left = feet[index(Side::Left)];
  p->plan.initial_right = feet[index(Side::Right)];
  if (active_) p->plan.defaults.initial_dsp_s = std::max(0.3, p->plan.defaults.dsp_time_s);
  try {
    p->gait = generator_.generate(p->plan);
  } catch (const gait::PlanError& e) {
    error = std::string("footsteps rejected by the planner: ") + e.what();
    return nullptr;
  } catch (const std::exception& e) {
    error = std::string("gait generation failed: ") + e.what();
    return nullptr;
  }
  p->walk = planner_.plan(p->gait);
  if (!p->walk.success || p->walk.q.size() < 2) {
    error = "whole-body IK failed: " + p->walk.message;
    return nullptr;
  }
  p->q_from = rig_->command.q_target;
  p->blend_cycles = static_cast<int>(std::lround(0.1 / options_.control_period_s));
  return p;
}

std::optional<std::string> Session::startOrQueue(gait::FootstepPlan plan, std::uint8_t mode, double arrival_s) {
  if (rig_->fall.fallen()) return std::string("the robot has fallen: reset or load a scenario first");
  if (mode == execution_mode::kQueue && active_) {
    if (queued_plan_) {
      // Append to the queue.
      for (auto& s : plan.steps) queued_plan_->steps.push_back(s);
    } else {
      queued_plan_ = std::move(plan);
      queued_arrival_s_ = arrival_s;
    }
    return std::nullopt;
  }
  std::string error;
  auto p = makePlan(plan, error);
  if (!p) return error;
  p->id = next_plan_id_++;
  p->arrival_s = arrival_s;
  p->latency_s = monotonicSeconds() - arrival_s;
  last_plan_latency_s_ = p->latency_s;
  queued_plan_.reset();  // override clears the queue
  if (active_ && !paused_) {
    p->replan = true;
    pending_override_ = std::move(p);
    emitWalking(walking_status::kReplanned, pending_override_->id, pending_override_->latency_s,
                "new plan ready; it takes over at the next double support");
  } else {
    retired_ = std::move(active_);
    active_ = std::move(p);
    paused_ = pause_requested_ = abort_requested_ = false;
    emitWalking(walking_status::kStarted, active_->id, active_->latency_s, "walking");
  }
  return std::nullopt;
}

std::optional<std::string> Session::footsteps(const FootstepRequest& r, double arrival_s) {
  return startOrQueue(planFromRequest(r), r.execution_mode, arrival_s);
}

std::optional<std::string> Session::route(const RouteRequest& r, double arrival_s) {
  RouteStepOptions o;
  o.step_length_m = r.step_length_m > 0 ? r.step_length_m : 0.25 * limits_.leg_length_m;
  const auto feet = plannedStartFeet();
  const double dx = feet[0].x_m - feet[1].x_m, dy = feet[0].y_m - feet[1].y_m;
  o.lateral_separation_m = std::max(std::hypot(dx, dy), limits_.min_lateral_separation_m);
  o.max_turn_per_step_rad = std::min(0.3, 0.5 * limits_.max_relative_yaw_rad);
  FootstepRequest as_steps;
  as_steps.header = r.header;
  as_steps.execution_mode = r.execution_mode;
  gait::FootstepPlan plan = planFromRequest(as_steps);
  plan.steps = routeFootsteps(r.waypoints, feet, terrain(), o);
  if (plan.steps.empty()) return std::string("route: the waypoints are where the robot stands (no footsteps)");
  if (plan.steps.size() > 1000)
    return "route needs " + std::to_string(plan.steps.size()) + " footsteps, more than the limit of 1000";
  return startOrQueue(std::move(plan), r.execution_mode, arrival_s);
}

std::optional<std::string> Session::terrainEdit(const TerrainEditRequest& r) {
  try {
    if (r.action == terrain_action::kAdd) {
      terrain::TerrainObject o;
      if (r.object_type == terrain_type::kSlope) {
        o = terrain::TerrainObject::ramp(r.object_id, r.center_m.head<2>(), r.size_m.x(), r.size_m.y(), r.height_start_m,
                                         r.height_end_m, r.yaw_rad);
      } else {
        o = terrain::TerrainObject::box(r.object_id, r.center_m, r.size_m, r.yaw_rad,
                                        r.object_type == terrain_type::kOverhead ? terrain::ObjectType::overhead
                                                                                 : terrain::ObjectType::box);
      }
      if (terrain().find(r.object_id)) return "object_id '" + r.object_id + "' already exists";
      rig_->world.addTerrainObject(o);
    } else if (r.action == terrain_action::kMove) {
      if (!terrain().find(r.object_id)) return "object_id '" + r.object_id + "' is not a terrain object";
      rig_->world.moveTerrainObject(r.object_id, r.delta_m, r.delta_yaw_rad);
    } else {
      if (!terrain().find(r.object_id)) return "object_id '" + r.object_id + "' is not a terrain object";
      rig_->world.removeTerrainObject(r.object_id);
    }
  } catch (const std::exception& e) {
    return std::string(e.what());
  }
  ++info_.revision;
  scenario_changed_ = true;
  return std::nullopt;
}

std::optional<std::string> Session::pause() {
  if (rig_->fall.fallen()) return std::string("the robot has fallen: nothing to pause");
  if (!active_) return std::string("pause: the robot is not walking");
  if (paused_) return std::string("pause: already paused");
  pause_requested_ = true;
  return std::nullopt;
}

std::optional<std::string> Session::resume() {
  if (rig_->fall.fallen()) return std::string("the robot has fallen: a plan never resumes after a fall");
  if (!active_ || (!paused_ && !pause_requested_)) return std::string("resume: the robot is not paused");
  pause_requested_ = false;
  if (paused_) {
    paused_ = false;
    emitWalking(walking_status::kResumed, active_->id, 0.0, "resumed");
  }
  return std::nullopt;
}

std::optional<std::string> Session::abort() {
  queued_plan_.reset();
  pending_override_.reset();
  if (active_) {
    abort_requested_ = true;
    if (paused_) {  // already in double support
      emitWalking(walking_status::kAborted, active_->id, 0.0, "aborted in double support; queue cleared");
      retired_ = std::move(active_);
      paused_ = pause_requested_ = abort_requested_ = false;
    }
  }
  return std::nullopt;
}

// ---- cycles -----------------------------------------------------------------------------------

void Session::beginCycle() {
  retired_.reset();
  if (!active_ && queued_plan_ && !rig_->fall.fallen()) {
    gait::FootstepPlan plan = std::move(*queued_plan_);
    queued_plan_.reset();
    std::string error;
    auto p = makePlan(plan, error);
    if (!p) {
      Event e;
      e.type = Event::Type::walking;
      e.t_s = time();
      e.status = walking_status::kAborted;
      e.text.set("queued plan rejected: " + error);
      emit(e);
      return;
    }
    p->id = next_plan_id_++;
    p->latency_s = monotonicSeconds() - queued_arrival_s_;
    active_ = std::move(p);
    emitWalking(walking_status::kStarted, active_->id, active_->latency_s, "queued plan started");
  }
}

void Session::switchTo(std::unique_ptr<ActivePlan> plan) {
  retired_ = std::move(active_);
  active_ = std::move(plan);
  active_->q_from = rig_->command.q_target;
}

void Session::step() {
  Rig& rig = *rig_;
  rig.motors.read(rig.state);
  const bool fallen = rig.fall.fallen();
  if (active_ && !fallen) {
    ActivePlan& a = *active_;
    const gait::GaitSample& s = a.gait.samples[std::min(a.k, a.gait.samples.size() - 1)];
    const int n = a.stepCount();
    if (s.step >= 0 && s.step < n) {
      if (s.phase == gait::SupportPhase::ssp && s.step > a.last_started) {
        a.last_started = s.step;
        Event e;
        e.type = Event::Type::footstep;
        e.t_s = time();
        e.plan_id = a.id;
        e.step_index = s.step;
        e.status = footstep_status::kStarted;
        const Side side = a.plan.steps[s.step].side;
        e.side = static_cast<std::uint8_t>(index(side));
        e.desired = a.gait.footholds[s.step + 1][index(side)];
        e.actual = solePose(side);
        emit(e);
      } else if (s.phase == gait::SupportPhase::dsp && s.step == a.last_started && s.step > a.last_completed) {
        a.last_completed = s.step;
        ++steps_completed_total_;
        Event e;
        e.type = Event::Type::footstep;
        e.t_s = time();
        e.plan_id = a.id;
        e.step_index = s.step;
        e.status = footstep_status::kCompleted;
        const Side side = a.plan.steps[s.step].side;
        e.side = static_cast<std::uint8_t>(index(side));
        e.desired = a.gait.footholds[s.step + 1][index(side)];
        e.actual = solePose(side);
        emit(e);
      }
    }
    const bool in_dsp = s.phase == gait::SupportPhase::dsp;
    const bool landed = s.step < 0 || s.step == a.last_completed || s.step >= n;
    if (in_dsp && landed && pending_override_) {
      const std::uint64_t id = pending_override_->id;
      const double latency = pending_override_->latency_s;
      switchTo(std::move(pending_override_));
      emitWalking(walking_status::kStarted, id, latency, "replanned walk took over");
    } else if (in_dsp && landed && abort_requested_) {
      emitWalking(walking_status::kAborted, a.id, 0.0, "aborted in double support; queue cleared");
      retired_ = std::move(active_);
      abort_requested_ = pause_requested_ = paused_ = false;
    } else if (in_dsp && landed && pause_requested_ && !paused_) {
      paused_ = true;
      pause_requested_ = false;
      emitWalking(walking_status::kPaused, a.id, 0.0, "paused in double support");
    }
  }
  if (active_ && !fallen && !paused_) {
    ActivePlan& a = *active_;
    const double dt = a.gait.dt_s;
    const auto& q = a.walk.q;
    const std::size_t k = std::min(a.k, q.size() - 1);
    if (a.blend_done < a.blend_cycles) {
      // Smooth blend (3 s^2 - 2 s^3) from the held targets to the plan's first postures.
      const double t = double(++a.blend_done) / a.blend_cycles;
      const double w = t * t * (3.0 - 2.0 * t);
      rig.command.q_target = (1.0 - w) * a.q_from + w * q[k];
      rig.command.q_dot_target.setZero();
    } else {
      rig.command.q_target = q[k];
      if (k + 1 < q.size())
        rig.command.q_dot_target = (q[k + 1] - q[k]) / dt;
      else
        rig.command.q_dot_target.setZero();
      ++a.k;
      if (a.k >= q.size()) {
        rig.command.q_dot_target.setZero();
        emitWalking(walking_status::kCompleted, a.id, 0.0, "plan completed");
        retired_ = std::move(active_);
      }
    }
  } else if (paused_ || fallen) {
    rig.command.q_dot_target.setZero();
  }
  rig.motors.write(rig.command);
  rig.runner.runCycle();
  ++cycle_;

  // Alarms (section 6.3's highest class): a fall, a joint at its limit, a motor fault.
  if (rig.fall.fallen() && !rig.fall_reported) {
    rig.fall_reported = true;
    const auto& f = *rig.fall.report();
    Event e;
    e.type = Event::Type::alarm;
    e.t_s = time();
    e.alarm_kind = alarm_kind::kFall;
    e.source.set(f.link);
    char msg[256];
    std::snprintf(msg, sizeof msg, "fall: %s (%s%s%s), pelvis %.3f m above the support", sim::reasonName(f.reason),
                  f.link.c_str(), f.terrain_id.empty() ? "" : " touched ", f.terrain_id.c_str(), f.pelvis_height_m);
    e.text.set(msg);
    emit(e);
    if (active_) {
      emitWalking(walking_status::kFell, active_->id, 0.0, msg);
      retired_ = std::move(active_);
    }
    pending_override_.reset();  // frees; a fall ends the walk (not a steady-state path)
    paused_ = pause_requested_ = abort_requested_ = false;
  }
  for (int j = 0; j < rig.state.size(); ++j) {
    const std::uint32_t f = rig.state.fault[j];
    const std::uint32_t rising = f & ~rig.prev_fault[j];
    rig.prev_fault[j] = f;
    if (!rising || time() - rig.last_alarm_t[j] < 1.0) continue;
    const bool limit = rising & hw::kFaultAtPositionLimit;
    const bool fault = rising & (hw::kFaultCommunication | hw::kFaultOverTemperature | hw::kFaultEncoder);
    if (!limit && !fault) continue;
    rig.last_alarm_t[j] = time();
    Event e;
    e.type = Event::Type::alarm;
    e.t_s = time();
    e.alarm_kind = limit ? alarm_kind::kJointLimit : alarm_kind::kMotorFault;
    e.source.set(model_.bodies[Model::bodyOfQ(j)].joint_name);
    char msg[160];
    std::snprintf(msg, sizeof msg, "%s: q = %.4f rad, fault bits 0x%x", limit ? "joint at its position limit" : "motor fault",
                  rig.state.q[j], f);
    e.text.set(msg);
    emit(e);
  }
}

void Session::fillState(StateSample& out) const {
  const Rig& rig = *rig_;
  out.t_s = time();
  out.cycle = cycle_;
  out.mode = mode();
  out.X_WPelvis = rig.world.pelvisPose();
  out.q = rig.state.q;
  out.q_dot = rig.state.q_dot;
  out.tau = rig.state.tau;
  out.p_WCogActual = rig.world.cog_W();
  const auto& r = rig.sensors.readings();
  out.p_WZmpMeasured = r.zmp.p_W;
  out.zmp_measured_valid = r.zmp.valid;
  for (int s = 0; s < 2; ++s) {
    out.foot_wrench[s].head<3>() = r.ft_A[s].force;
    out.foot_wrench[s].tail<3>() = r.ft_A[s].torque;
  }
  if (active_) {
    const auto& a = *active_;
    const auto& g = a.gait.samples[std::min(a.k, a.gait.samples.size() - 1)];
    out.support_phase = g.phase == gait::SupportPhase::ssp ? 1 : 0;
    out.stance_side = static_cast<std::uint8_t>(index(g.stance));
    out.step_index = g.step;
    out.steps_total = a.stepCount();
    out.p_WCogPlanned = g.p_WCog;
    out.p_WZmpRef = g.p_WZmpRef;
    out.p_WZmpModel = g.p_WZmpModel;
  } else {
    // Standing: the reference is the midpoint of the soles at the measured COG height.
    out.support_phase = 0;
    out.step_index = -1;
    out.steps_total = 0;
    const Pose l = solePose(Side::Left), rr = solePose(Side::Right);
    const Eigen::Vector3d mid = 0.5 * (l.p + rr.p);
    out.p_WCogPlanned = Eigen::Vector3d(mid.x(), mid.y(), out.p_WCogActual.z());
    out.p_WZmpRef = mid;
    out.p_WZmpModel = mid;
  }
}

}  // namespace walk::server
