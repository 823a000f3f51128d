#include "walk/server/session.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <thread>

#include "walk/model/data_dir.hpp"
#include "walk/gait/foot_pose.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/control/planned_torques.hpp"
#include "walk/gait/terrain_gait_options.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/robot_facts.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/scenario/scenario_run.hpp"
#include "walk/scenario/mass_error.hpp"
#include "walk/server/session_scenario.hpp"
#include "walk/server/validation.hpp"
#include "walk/sim/fall_detector.hpp"
#include "walk/sim/sensors.hpp"
#include "walk/sim/sim_runner.hpp"
#include "walk/sim/simulated_motors.hpp"
#include "walk/sim/world.hpp"

namespace walk::server {

// A plan (real time) not ready this long after its request is refused, not walked: with the
// validation's work bounds a route or footstep plan is ready in milliseconds (docs/SERVER.md).
constexpr double kPlanBudget_s = 2.0;

// The simulated robot of one scenario.
struct Session::Rig {
  Rig(const Model& model, const scenario::Scenario& s, double physics_dt_s, int solver_iterations)
      : world(model, s.terrain, [&] {
          sim::WorldParams p;
          p.physics_dt_s = physics_dt_s;
          p.solver_iterations = solver_iterations;
          return p;
        }()),
        motors(world),
        sensors(world, [&] {
          sim::SensorParams p;
          p.force_noise_N = s.sim.force_noise_N;
          p.torque_noise_Nm = s.sim.torque_noise_Nm;
          p.ft_cutoff_hz = s.sim.ft_cutoff_hz;
          p.seed = s.sim.sensor_seed;
          return p;
        }()),
        command(model.nq()),
        state(model.nq()),
        prev_fault(static_cast<std::size_t>(model.nq()), 0u),
        last_alarm_t(static_cast<std::size_t>(model.nq()), -1e9) {}
  sim::World world;
  sim::SimulatedMotors motors;
  sim::Sensors sensors;
  std::unique_ptr<sim::FallDetector> fall;
  std::unique_ptr<sim::SimRunner> runner;
  hw::JointCommand command;
  hw::JointState state;
  std::vector<std::uint32_t> prev_fault;
  std::vector<double> last_alarm_t;
  bool fall_reported = false;
  std::unique_ptr<CanMotorBackend> can;  // motor backend `can`: the world is stepped by its emulator
};

// The walk the active controller executes.
struct Session::Walk {
  std::uint64_t id = 0;
  PlanKind kind = PlanKind::steps;
  bool abort = false;
  std::shared_ptr<const gait::GaitTrajectory> gait;
  std::vector<gait::FootstepPlanStep> steps;
  std::optional<scenario::Route> route;
  gait::PlanDefaults defaults;
  gait::CogHeightSpec cog_height;
  int last_started = -1, last_completed = -1;
  bool end_reported = false, failure_reported = false;
  // A stop (pause / abort) of a walk: that walk's plan id, its steps done before the stop's first
  // step and its step count (the paused status reports the walk's progress, resume its id).
  std::uint64_t origin_id = 0;
  int origin_done = 0, origin_total = 0;
  int stepCount() const { return static_cast<int>(steps.size()); }
};

Session::Session(const SessionOptions& options, EventQueue& events)
    : options_(options), events_(events), model_(loadRobot(options.model)) {
  if (options_.scenarios_dir.empty()) options_.scenarios_dir = walk::dataDir() + "/scenarios";
  scenario::Scenario s = options_.scenario.empty() ? defaultScenario(model_.name)
                                                   : loadNamedScenario(options_.scenarios_dir, options_.scenario, model_.name);
  build(s);
  scenario_ = std::move(s);
  if (options_.async_planning) planner_ = std::make_unique<PlannerThread>();
}

Session::~Session() {
  planner_.reset();  // joins the planner thread before the controllers go
}

void Session::build(const scenario::Scenario& s) {
  if (std::abs(s.sim.control_period_s - options_.control_period_s) > 1e-12)
    throw std::runtime_error("scenario '" + s.name + "': sim.control_period_s " + std::to_string(s.sim.control_period_s) +
                             " s differs from the server's control period " + std::to_string(options_.control_period_s) + " s");
  // A job in flight uses the spare controller and the generator: wait for it.
  while (in_flight_ && planner_ && !waiting_) {
    PlanResult r;
    if (planner_->poll(r)) in_flight_ = false;
    else std::this_thread::yield();
  }
  in_flight_ = false;
  waiting_ = false;
  in_flight_intent_.reset();
  pending_.reset();
  ready_.reset();
  ready_intent_.reset();
  walk_.reset();
  paused_ = false;
  paused_steps_.clear();
  paused_route_.reset();
  walked_since_load_ = false;
  zmp_error_ = {};

  planner_model_ = std::make_unique<Model>(scenario::perturbMasses(model_, s.mass_error.fraction, s.mass_error.seed));
  // Limits, gait options (the terrain preset: it changes nothing on flat ground, and lets the robot
  // step onto blocks and stairs) and controller options as ScenarioRun takes them (scenario_run.hpp).
  limits_ = scenario::scenarioGaitLimits(s, *planner_model_);
  generator_ = std::make_unique<gait::GaitGenerator>(limits_, scenario::scenarioGaitOptions(s));
  route_planner_ = std::make_unique<scenario::RoutePlanner>(limits_);
  active_ = 0;
  controller_started_ = false;

  // Defaults of footstep and route requests: the scenario's timing and COG height, else the robot
  // profile's request defaults, else derived from the robot's leg (derivedWalkDefaults).
  const DerivedWalkDefaults derived = derivedWalkDefaults(limits_.leg_length_m, limits_.zero_posture_cog_height_m);
  const RobotRequestDefaults& profile = model_.profile.request;
  auto pick = [](double from_profile, double derived_value) {
    return std::isfinite(from_profile) ? from_profile : derived_value;
  };
  request_defaults_ = gait::PlanDefaults{};
  request_defaults_.step_time_s = pick(profile.step_time_s, derived.step_time_s);
  request_defaults_.dsp_time_s = pick(profile.dsp_time_s, derived.dsp_time_s);
  request_defaults_.swing_height_m = pick(profile.swing_height_m, derived.swing_height_m);
  request_defaults_.initial_dsp_s = pick(profile.initial_dsp_s, request_defaults_.initial_dsp_s);
  request_defaults_.final_dsp_s = pick(profile.final_dsp_s, request_defaults_.final_dsp_s);
  request_cog_height_ = gait::CogHeightSpec{};
  request_cog_height_.mode = gait::CogHeightMode::terrain;
  request_cog_height_.height_m = pick(profile.cog_height_m, derived.cog_height_m);
  if (s.timing) request_defaults_ = *s.timing;
  if (s.plan) request_defaults_ = s.plan->defaults;
  if (s.cog_height && s.cog_height->mode != gait::CogHeightMode::profile) request_cog_height_.height_m = s.cog_height->height_m;
  if (s.plan && s.plan->cog_height.mode != gait::CogHeightMode::profile) request_cog_height_.height_m = s.plan->cog_height.height_m;
  request_cog_height_.mode = gait::CogHeightMode::terrain;  // requests walk over any terrain

  // Where the robot starts and in which posture: the first sample of the scenario's own walk
  // (scenario::scenarioWalk, as ScenarioRun), or of a step in place for a scenario without a walk.
  scenario_gait_.reset();
  scenario_steps_.clear();
  scenario_walk_error_.clear();
  if (s.plan || s.route) {
    try {
      scenario::ScenarioWalk w = scenario::scenarioWalk(s, limits_);
      start_feet_ = {*w.plan.initial_left, *w.plan.initial_right};
      scenario_steps_ = std::move(w.plan.steps);
      scenario_gait_ = std::make_shared<const gait::GaitTrajectory>(std::move(w.gait));
    } catch (const std::exception& e) {
      scenario_walk_error_ = e.what();  // "run" reports it; the robot stands at the start pose
    }
  }
  // The controllers: the robot profile's terrain gait for the scenario's own walk (its footholds),
  // as ScenarioRun chooses it.
  gait::FootstepPlan own_walk;
  if (scenario_gait_) {
    own_walk.initial_left = start_feet_[0];
    own_walk.initial_right = start_feet_[1];
    own_walk.steps = scenario_steps_;
  }
  const control::ControllerOptions copts =
      scenario::scenarioControllerOptions(s, std::nullopt, scenario_gait_ ? &own_walk : nullptr);
  for (auto& c : controllers_) c = std::make_unique<control::WalkingController>(*planner_model_, copts);
  gait::GaitTrajectory posture_gait;
  if (!scenario_gait_) {
    if (s.plan && s.plan->initial_left && s.plan->initial_right && !s.start_given)
      start_feet_ = {*s.plan->initial_left, *s.plan->initial_right};
    else if (s.plan && !s.start_given)
      start_feet_ = gait::initialFeet(*s.plan, limits_);
    else
      start_feet_ = scenario::feetAtStart(s.start, limits_, s.terrain);
    gait::FootstepPlan posture_plan;
    posture_plan.robot = planner_model_->name;
    posture_plan.terrain = s.terrain;
    posture_plan.defaults = s.plan ? s.plan->defaults : (s.timing ? *s.timing : request_defaults_);
    posture_plan.cog_height = s.plan ? s.plan->cog_height : (s.cog_height ? *s.cog_height : request_cog_height_);
    if (posture_plan.cog_height.mode != gait::CogHeightMode::constant &&
        posture_plan.cog_height.mode != gait::CogHeightMode::terrain)
      posture_plan.cog_height = request_cog_height_;
    posture_plan.initial_left = start_feet_[0];
    posture_plan.initial_right = start_feet_[1];
    posture_plan.steps = {gait::FootstepPlanStep{Side::Right, start_feet_[1], {}, {}, {}, {}}};
    try {
      posture_gait = generator_->generate(posture_plan);
    } catch (const std::exception& e) {
      throw std::runtime_error("scenario '" + s.name + "': the start pose is rejected: " + e.what());
    }
  }
  const gait::GaitTrajectory& start_gait = scenario_gait_ ? *scenario_gait_ : posture_gait;
  Eigen::VectorXd q0;
  try {
    q0 = control::WalkingController::initialPosture(*planner_model_, start_gait, copts);
  } catch (const std::exception& e) {
    throw std::runtime_error("scenario '" + s.name + "': no standing posture: " + e.what());
  }

  rig_.reset();
  rig_ = std::make_unique<Rig>(model_, s, s.sim.physics_dt_s, physicsSolverIterations(options_.motor_backend));
  rig_->world.setRobotState(q0, Eigen::VectorXd::Zero(model_.nq()), scenario::startPelvisPose(model_, q0, start_gait));
  const Pose X_WP = rig_->world.pelvisPose();
  rig_->fall = std::make_unique<sim::FallDetector>(
      rig_->world, X_WP.p.z() - rig_->world.terrain().groundHeight(X_WP.p.x(), X_WP.p.y(), X_WP.p.z()));
  rig_->runner = std::make_unique<sim::SimRunner>(rig_->world, rig_->motors, rig_->sensors, rig_->fall.get(),
                                                  options_.control_period_s);
  rig_->command.q_target = q0;
  rig_->command.q_dot_target.setZero();
  rig_->command.tau_ff.setZero();
  if (copts.feedforward_torque) {
    // Standing until the first walk: the feed-forward torques of the start sample (the
    // controller's first command), so that the servos hold the start posture instead of sagging
    // under gravity by tau / kp.
    control::PlannedTorqueWorkspace ws(*planner_model_);
    const Eigen::VectorXd zero = Eigen::VectorXd::Zero(model_.nq());
    control::plannedTorqueAt(*planner_model_, limits_, start_gait.samples.front(), q0, zero, zero, ws, rig_->command.tau_ff);
  }
  rig_->command.kp = controllers_[0]->kp();
  rig_->command.kd = controllers_[0]->kd();
  rig_->motors.write(rig_->command);
  if (options_.motor_backend.kind == MotorBackendKind::can) {
    rig_->can = std::make_unique<CanMotorBackend>(model_, rig_->world, rig_->sensors, rig_->fall.get(), options_.control_period_s,
                                                  options_.motor_backend, rig_->command.kp, rig_->command.kd);
    rig_->can->start(rig_->command);
    rig_->can->read(rig_->state);
  }

  load_cycle_ = cycle_;
  info_.name = s.name;
  info_.model = model_.name;
  info_.yaml = s.source;
  ++info_.revision;
  scenario_changed_ = true;
}

double Session::time() const { return rig_->world.time(); }
const terrain::Terrain& Session::terrain() const { return rig_->world.terrain(); }
const hw::JointCommand& Session::lastCommand() const { return rig_->command; }

bool Session::walking() const { return walk_ && controller_started_ && controllers_[active_]->running(); }

std::uint8_t Session::mode() const {
  if (rig_->fall->fallen()) return robot_mode::kFallen;
  if (paused_) return robot_mode::kPaused;
  if (walking() && !(walk_->kind == PlanKind::stop && walk_->end_reported)) return robot_mode::kWalking;
  return robot_mode::kStanding;
}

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
  e.steps_completed = walk_ ? walk_->last_completed + 1 : 0;
  e.steps_total = walk_ ? walk_->stepCount() : 0;
  if (walk_ && walk_->origin_id != 0) {
    e.steps_total = walk_->origin_total;
    e.steps_completed = std::min(walk_->origin_total, walk_->origin_done + walk_->last_completed + 1);
  }
  e.replan_latency_s = latency_s;
  e.zmp_error_mean_m = zmp_error_.mean_m();
  e.zmp_error_max_m = zmp_error_.max_m();
  e.zmp_error_samples = zmp_error_.count();
  e.text.set(detail);
  emit(e);
}

void Session::replyTo(const ReplyTo& to, const std::optional<std::string>& reason) {
  if (!to.valid) return;
  Event e;
  e.type = Event::Type::reply;
  e.t_s = time();
  e.client_id = to.client_id;
  e.seq = to.seq;
  e.request_kind = to.kind;
  e.accepted = !reason;
  e.text.set(reason ? *reason : std::string("accepted"));
  emit(e);
}

std::array<gait::FootPlacement, 2> Session::standingFeet() const {
  std::array<gait::FootPlacement, 2> feet;
  for (Side side : {Side::Left, Side::Right}) {
    const Pose X = solePose(side);
    feet[index(side)] = {X.p.x(), X.p.y(), terrain().groundHeight(X.p.x(), X.p.y(), X.p.z() + 0.01), gait::headingOf(X.R)};
  }
  return feet;
}

std::vector<gait::FootstepPlanStep> Session::remainingSteps(int k) const {
  std::vector<gait::FootstepPlanStep> out;
  if (!walk_ || !walk_->gait) return out;
  const auto& g = *walk_->gait;
  const int kk = std::clamp(k, 0, static_cast<int>(g.samples.size()) - 1);
  const int first = std::max(0, g.samples[kk].step + 1);
  for (int j = first; j < walk_->stepCount(); ++j) out.push_back(walk_->steps[j]);
  return out;
}

std::optional<scenario::Route> Session::remainingRoute() const {
  if (!walk_ || !walk_->route) return std::nullopt;
  scenario::Route r = *walk_->route;
  const Pose l = solePose(Side::Left), rr = solePose(Side::Right);
  const Eigen::Vector2d m = 0.5 * (l.p + rr.p).head<2>();
  auto xy = [](const scenario::Waypoint& w) { return Eigen::Vector2d(w.x_m, w.y_m); };
  // Waypoints already passed: on the way to the next one, nearer to it than the passed one is.
  while (r.waypoints.size() > 1 && (m - xy(r.waypoints[1])).norm() < (xy(r.waypoints[0]) - xy(r.waypoints[1])).norm())
    r.waypoints.erase(r.waypoints.begin());
  return r;
}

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

HandlerResult Session::submit(Intent intent) {
  if (rig_->fall->fallen()) return HandlerResult::rejected("the robot has fallen: reset or load a scenario first");
  // A stop is let through a following safe stop: it is how the walk ends (session_motor_backend.cpp).
  if (rig_->can && rig_->can->safeStopped() && !(intent.kind == PlanKind::stop && rig_->can->safeStopFollowing()))
    return HandlerResult::rejected("the motors are in a safe stop: " + rig_->can->alarmText());
  if (!planner_) {
    // Lockstep: plan now; the reply carries the verdict.
    in_flight_intent_ = std::move(intent);
    in_flight_ = true;
    if (!dispatch(*in_flight_intent_)) return HandlerResult::rejected("the plan could not be dispatched");
    return {sync_error_, false};
  }
  if (pending_) replyTo(pending_->reply, std::string("superseded by a newer request before it was planned"));
  // A newer walk (not queued) preempts the plan in flight: its result is dropped when it comes.
  if (in_flight_ && in_flight_intent_ && intent.kind != PlanKind::stop && !intent.queue &&
      in_flight_intent_->kind != PlanKind::stop && in_flight_intent_->cancelled.empty())
    in_flight_intent_->cancelled = "superseded by a newer request while it was planned";
  pending_ = std::move(intent);
  if (!in_flight_) {
    in_flight_intent_ = std::move(*pending_);
    pending_.reset();
    in_flight_ = true;
    dispatch(*in_flight_intent_);
  }
  return {std::nullopt, true};
}

bool Session::dispatch(Intent& it) {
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
      waiting_ = true;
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
  job.plan.terrain = rig.world.terrain();
  if (it.kind == PlanKind::steps) job.plan.steps = it.steps;
  if (job.prepared) job.plan.steps = scenario_steps_;
  job.route = it.route;
  job.height_sweep = it.height_sweep;
  job.stop_ramp_s = std::max(0.3, it.defaults.dsp_time_s);
  job.q_now = rig.command.q_target + (lead * T) * rig.command.q_dot_target;
  job.controller = controllers_[1 - active_].get();
  job.generator = generator_.get();
  job.route_planner = route_planner_.get();
  if (!planner_) {
    sync_error_ = take(runPlanJob(job));
    handOver();
    return true;
  }
  if (!planner_->submit(std::move(job))) {
    in_flight_ = false;
    replyTo(it.reply, std::string("server busy: the planner queue is full, send it again"));
    in_flight_intent_.reset();
    return false;
  }
  return true;
}

std::optional<std::string> Session::take(PlanResult&& r) {
  in_flight_ = false;
  Intent it = std::move(*in_flight_intent_);
  in_flight_intent_.reset();
  std::optional<std::string> reason;
  if (rig_->fall->fallen()) {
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
  } else if (r.spliced && (!walking() || walk_->gait != it.base)) {
    // The walk changed while this was planned: plan again from the current state.
    ++it.attempts;
    if (it.attempts > 4) {
      reason = "re-plan failed: the walk kept changing while it was planned";
    } else {
      in_flight_intent_ = std::move(it);
      in_flight_ = true;
      dispatch(*in_flight_intent_);
      return std::nullopt;
    }
  } else {
    ready_ = std::move(r);
    ready_intent_ = std::move(it);
  }
  if (planner_) {
    if (reason) replyTo(it.reply, reason);
    else if (ready_intent_) replyTo(ready_intent_->reply, std::nullopt);
  }
  return reason;
}

void Session::handOver() {
  if (!ready_) return;
  PlanResult& r = *ready_;
  if (r.spliced) {
    if (!walking() || walk_->gait != ready_intent_->base) {
      // Walk ended or changed (the controller finished or failed) before the take-over.
      Intent it = std::move(*ready_intent_);
      ready_.reset();
      ready_intent_.reset();
      it.reply.valid = false;  // already replied
      ++it.attempts;
      if (it.attempts <= 4 && !rig_->fall->fallen()) {
        in_flight_intent_ = std::move(it);
        in_flight_ = true;
        dispatch(*in_flight_intent_);
      }
      return;
    }
    const int k = controllers_[active_]->cycle();
    if (k < r.k_splice) return;  // not yet
    if (k > r.k_splice) {        // missed the take-over sample: plan again with more lead
      Intent it = std::move(*ready_intent_);
      ready_.reset();
      ready_intent_.reset();
      it.reply.valid = false;
      ++it.attempts;
      if (it.attempts <= 4) {
        in_flight_intent_ = std::move(it);
        in_flight_ = true;
        dispatch(*in_flight_intent_);
      } else {
        emitWalking(walking_status::kFailed, walk_->id, 0.0, "re-plan missed its take-over sample 4 times");
      }
      return;
    }
  }
  Intent it = std::move(*ready_intent_);
  ready_intent_.reset();
  if (!planner_ && r.spliced && it.dispatch_cycle != r.k_splice) {
    // Lockstep: planned at the request, taking over at the landing; start the controller again
    // from the posture it takes over (between cycles, the clock waits).
    try {
      controllers_[1 - active_]->start(*r.gait, rig_->command.q_target);
    } catch (const std::exception& e) {
      emitWalking(walking_status::kFailed, walk_->id, 0.0, std::string("re-plan: controller: ") + e.what());
      ready_.reset();
      return;
    }
  }
  active_ = 1 - active_;
  controller_started_ = true;
  auto w = std::make_unique<Walk>();
  w->id = r.id;
  w->kind = r.kind;
  w->abort = it.abort;
  w->gait = r.gait;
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
  char detail[160];
  std::snprintf(detail, sizeof detail, "plan ready %.2f ms after the request (gait %.2f ms, controller start %.2f ms)",
                1e3 * last_plan_latency_s_, 1e3 * last_gait_latency_s_, 1e3 * (r.ready_s - r.gait_ready_s));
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
  if (r.spliced) {
    ++replans_;
    emitWalking(walking_status::kReplanned, walk_->id, last_plan_latency_s_, detail);
  }
  if (r.kind != PlanKind::stop) emitWalking(walking_status::kStarted, walk_->id, last_plan_latency_s_, detail);
  ready_.reset();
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
  // whose footprint comes within the body's reach of a remaining foothold or of the feet's middle,
  // between the soles and the top of the robot.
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
  const double reach = 0.5 * std::abs(limits_.p_PelvisLeftSole_xy.y() - limits_.p_PelvisRightSole_xy.y()) +
                       limits_.footLength() + 0.05;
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
      rig_->world.addTerrainObject(terrain().rested(o));  // on the ground or an object unless it floats
    } else if (r.action == terrain_action::kMove) {
      if (!terrain().find(r.object_id)) return HandlerResult::rejected("object_id '" + r.object_id + "' is not a terrain object");
      // As a user means it: a resting box raised by dz gets its top dz higher, its bottom stays.
      const terrain::TerrainObject old = *terrain().find(r.object_id);
      const terrain::TerrainObject moved = terrain().moved(r.object_id, r.delta_m, r.delta_yaw_rad);
      if (auto e = checkObjectInWorld(moved, options_.world_bound_m, options_.world_bound_z_m))
        return HandlerResult::rejected("move: " + *e);
      rig_->world.removeTerrainObject(r.object_id);
      try {
        rig_->world.addTerrainObject(moved);
      } catch (...) {
        rig_->world.addTerrainObject(old);
        throw;
      }
    } else {
      if (!terrain().find(r.object_id)) return HandlerResult::rejected("object_id '" + r.object_id + "' is not a terrain object");
      rig_->world.removeTerrainObject(r.object_id);
    }
  } catch (const std::exception& e) {
    return HandlerResult::rejected(e.what());
  }
  ++info_.revision;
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
  if (rig_->fall->fallen()) return HandlerResult::rejected("the robot has fallen: nothing to pause");
  if (paused_) return HandlerResult::rejected("pause: already paused");
  if (!walking()) return HandlerResult::rejected("pause: the robot is not walking");
  if (walk_->kind == PlanKind::stop) return HandlerResult::rejected("pause: the robot is already stopping");
  return submitStop(false, arrival_s);
}

HandlerResult Session::resume(double arrival_s, const ReplyTo& reply) {
  if (rig_->fall->fallen()) return HandlerResult::rejected("the robot has fallen: a plan never resumes after a fall");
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
  if (in_flight_ && in_flight_intent_ && in_flight_intent_->kind != PlanKind::stop && in_flight_intent_->cancelled.empty())
    in_flight_intent_->cancelled = "aborted while it was planned";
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
  if (rig_->fall->fallen()) return HandlerResult::rejected("the robot has fallen: reset or load a scenario first");
  if (!scenario_.plan && !scenario_.route)
    return HandlerResult::rejected("run: scenario '" + scenario_.name + "' has no plan or route");
  if (walking()) return HandlerResult::rejected("run: the robot is walking; abort first");
  if (!scenario_walk_error_.empty() && !walked_since_load_) return HandlerResult::rejected("run: " + scenario_walk_error_);
  if (!walked_since_load_ && cycle_ != load_cycle_ && options_.motor_backend.kind == MotorBackendKind::sim) {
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

// ---- cycles -----------------------------------------------------------------------------------

void Session::beginCycle() {
  if (stop_after_failed_replan_ && !in_flight_) {
    stop_after_failed_replan_ = false;
    abort(monotonicSeconds());
  }
  if (planner_) {
    if (waiting_ && in_flight_intent_ &&
        (!walking() || controllers_[active_]->cycle() >= in_flight_intent_->wait_until_cycle)) {
      waiting_ = false;
      dispatch(*in_flight_intent_);
    }
    PlanResult r;
    while (in_flight_ && !waiting_ && planner_->poll(r)) take(std::move(r));
    if (!in_flight_ && pending_ && !ready_) {
      in_flight_intent_ = std::move(*pending_);
      pending_.reset();
      in_flight_ = true;
      dispatch(*in_flight_intent_);
    }
  }
  handOver();
}

void Session::step() {
  Rig& rig = *rig_;
  if (rig.can) rig.can->read(rig.state);
  else rig.motors.read(rig.state);
  const bool fallen = rig.fall->fallen();
  if (controller_started_ && !fallen) {
    control::WalkingController& c = *controllers_[active_];
    const bool ran = c.running();
    c.update(rig.state, rig.sensors.readings(), rig.command);
    if (ran && walk_) {
      Walk& w = *walk_;
      const control::CycleRecord& rec = c.lastRecord();
      if (rec.zmp_measured_valid && !c.failed()) zmp_error_.add(rec.p_WZmpRef, rec.p_WZmpMeasured);
      const int n = w.stepCount();
      if (!c.failed() && rec.step >= 0 && rec.step < n) {
        const bool start = rec.phase == gait::SupportPhase::ssp && rec.step > w.last_started;
        const bool done = rec.phase == gait::SupportPhase::dsp && rec.step == w.last_started && rec.step > w.last_completed;
        if (start || done) {
          if (start) w.last_started = rec.step;
          if (done) {
            w.last_completed = rec.step;
            ++steps_completed_total_;
          }
          Event e;
          e.type = Event::Type::footstep;
          e.t_s = time();
          e.plan_id = w.id;
          e.step_index = rec.step;
          e.status = start ? footstep_status::kStarted : footstep_status::kCompleted;
          const Side side = w.steps[static_cast<std::size_t>(rec.step)].side;
          e.side = static_cast<std::uint8_t>(index(side));
          e.desired = w.gait->footholds[static_cast<std::size_t>(rec.step + 1)][index(side)];
          e.actual = solePose(side);
          emit(e);
        }
      }
      if (c.failed() && !w.failure_reported) {
        w.failure_reported = true;
        char msg[300];
        std::snprintf(msg, sizeof msg, "controller stopped: %s", c.error().c_str());
        emitWalking(walking_status::kFailed, w.id, 0.0, msg);
      } else if (w.kind == PlanKind::stop && !w.end_reported && rec.phase == gait::SupportPhase::dsp && rec.step >= n) {
        w.end_reported = true;
        if (w.abort) {
          emitWalking(walking_status::kAborted, w.id, 0.0, "aborted in double support; queue cleared");
        } else {
          paused_ = true;
          emitWalking(walking_status::kPaused, w.origin_id != 0 ? w.origin_id : w.id, 0.0, "paused in double support");
        }
      } else if (c.finished() && w.kind != PlanKind::stop && !w.end_reported) {
        w.end_reported = true;
        if (c.ikFailures() > 0) {
          // Cycles whose IK missed a task (the best posture was held), reported with the walk.
          char msg[300];
          std::snprintf(msg, sizeof msg, "plan completed; the IK missed a task by > 10 mm in %d cycles, first: %s",
                        c.ikFailures(), c.ikFailureText());
          emitWalking(walking_status::kCompleted, w.id, 0.0, msg);
        } else {
          emitWalking(walking_status::kCompleted, w.id, 0.0, "plan completed");
        }
      }
    }
  } else if (fallen) {
    rig.command.q_dot_target.setZero();
  }
  if (rig.can) {
    const CanMotorBackend::Change change = rig.can->cycle(rig.command);  // the emulator steps the world
    if (change != CanMotorBackend::Change::none) onMotorBackendChange(change, *rig.can, rig.command, walk_ ? walk_->id : 0);
    // A following safe stop (session_motor_backend.cpp) holds once the stop into double support
    // has finished, at once when there is no stop under way.
    if (rig.can->safeStopFollowing() && !(walking() && !rig.fall->fallen() && (walk_->kind == PlanKind::stop || planning()))) {
      rig.can->holdSafeStop(rig.fall->fallen() ? can::SafeStopHold::measured : can::SafeStopHold::last_command);
      onMotorBackendChange(CanMotorBackend::Change::held, *rig.can, rig.command, walk_ ? walk_->id : 0);
    }
  } else {
    rig.motors.write(rig.command);
    rig.runner->runCycle();
  }
  ++cycle_;

  // Alarms (section 6.3's highest class): a fall, a joint at its limit, a motor fault.
  if (rig.fall->fallen() && !rig.fall_reported) {
    rig.fall_reported = true;
    const auto& f = *rig.fall->report();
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
    emitWalking(walking_status::kFell, walk_ ? walk_->id : 0, 0.0, msg);
    paused_ = false;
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
  out.X_WSole[0] = solePose(Side::Left);
  out.X_WSole[1] = solePose(Side::Right);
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
  if (walking()) {
    const control::CycleRecord& rec = controllers_[active_]->lastRecord();
    out.support_phase = rec.phase == gait::SupportPhase::ssp ? 1 : 0;
    out.stance_side = static_cast<std::uint8_t>(index(rec.stance));
    out.step_index = rec.step;
    out.steps_total = walk_->stepCount();
    out.p_WCogPlanned = rec.p_WCogPlanned;
    out.p_WZmpRef = rec.p_WZmpRef;
    out.p_WZmpModel = rec.p_WZmpModel;
  } else {
    // Standing: the reference is the midpoint of the soles at the measured COG height.
    out.support_phase = 0;
    out.step_index = -1;
    out.steps_total = 0;
    const Eigen::Vector3d mid = 0.5 * (out.X_WSole[0].p + out.X_WSole[1].p);
    out.p_WCogPlanned = Eigen::Vector3d(mid.x(), mid.y(), out.p_WCogActual.z());
    out.p_WZmpRef = mid;
    out.p_WZmpModel = mid;
  }
}

}  // namespace walk::server
