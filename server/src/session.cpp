#include "walk/server/session.hpp"

#include "session_internal.hpp"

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
#include "walk/scenario/terrain_generator.hpp"
#include "walk/server/session_scenario.hpp"
#include "walk/server/validation.hpp"

namespace walk::server {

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
  // A job on the planner thread uses the spare controller and the generator: wait for it.
  while (plan_state_ == PlanState::planning && planner_) {
    PlanResult r;
    if (planner_->poll(r)) break;
    std::this_thread::yield();
  }
  enter(PlanState::idle);  // every plan and request of the old scenario is dropped
  plan_.reset();
  ready_.reset();
  pending_.reset();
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
  const scenario::GeneratorWalk defaults = scenario::requestWalkDefaults(model_, limits_);
  request_defaults_ = defaults.timing;
  request_cog_height_ = gait::CogHeightSpec{};
  request_cog_height_.mode = gait::CogHeightMode::terrain;
  request_cog_height_.height_m = defaults.cog_height_m;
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
      scenario::ScenarioWalk w = scenario::scenarioWalk(s, limits_, planner_model_.get());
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
  control::ControllerOptions copts = scenario::scenarioControllerOptions(s, std::nullopt, scenario_gait_ ? &own_walk : nullptr);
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

  // The request walks' posture pull (SessionOptions::posture_gain): towards the standing posture,
  // the same for every walk of the session; the scenario's own walk keeps its own (PlanJob).
  for (auto& c : controllers_) c->setPostureReference(options_.posture_gain > 0.0 ? q0 : Eigen::VectorXd(), options_.posture_gain);
  rig_.reset();
  rig_ = std::make_unique<Rig>(model_, s, physicsSolverIterations(options_.motor_backend, model_.name), q0,
                               scenario::startPelvisPose(model_, q0, start_gait));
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
  rig_->hardware = motorBackendRobot(options_.motor_backend, model_, rig_->sim, options_.control_period_s, rig_->command);
  // Drives that keep their own gains: the stabiliser's plant gains from their stiffness.
  if (rig_->hardware)
    for (auto& c : controllers_) c->setServoStiffness(rig_->hardware->ownServoStiffness());
  // A robot with hardware behind it cannot be set up again for "run" (run()); the simulation can.
  robot_resettable_ = rig_->hardware == nullptr;

  load_cycle_ = cycle_;
  info_.name = s.name;
  info_.model = model_.name;
  info_.yaml = s.source;
  ++info_.revision;
  info_.terrain = terrain();
  scenario_changed_ = true;
  notePlan(false);  // standing: no plan
}

double Session::time() const { return rig_->sim.time(); }
const terrain::Terrain& Session::terrain() const { return rig_->sim.world().terrain(); }
const hw::JointCommand& Session::lastCommand() const { return rig_->command; }

bool Session::walking() const { return walk_ && controller_started_ && controllers_[active_]->running(); }

std::uint8_t Session::mode() const {
  if (rig_->sim.fallen()) return robot_mode::kFallen;
  if (paused_) return robot_mode::kPaused;
  if (walking() && !(walk_->kind == PlanKind::stop && walk_->end_reported)) return robot_mode::kWalking;
  return robot_mode::kStanding;
}

Pose Session::solePose(Side side) const {
  const Leg& leg = model_.legs[index(side)];
  return rig_->sim.world().bodyPose(leg.foot_body) * model_.frames[leg.sole_frame].X_BF;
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

}  // namespace walk::server
