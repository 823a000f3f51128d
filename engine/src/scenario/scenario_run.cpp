// One scenario run in Bullet, cycle by cycle (scenario_run.hpp).
#include "walk/scenario/scenario_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <tuple>

#include "walk/cog_opt/optimised_plan.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/plan_validation.hpp"
#include "walk/gait/terrain_gait_options.hpp"
#include "walk/gait/support_schedule.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/scenario/envelope.hpp"
#include "walk/scenario/mass_error.hpp"
#include "walk/scenario/route_planner.hpp"
#include "walk/scenario/terrain_generator.hpp"
#include "walk/scenario/velocity_timed_gait.hpp"
#include "walk/scenario/walk_context.hpp"

namespace walk::scenario {

namespace {

constexpr std::array<LegJoint, 6> kLegJoints = {LegJoint::HipYaw,     LegJoint::HipRoll,    LegJoint::HipPitch,
                                               LegJoint::KneePitch,  LegJoint::AnklePitch, LegJoint::AnkleRoll};

}  // namespace

// The feet beside each other at the zero-posture sole offsets around `start`, on the terrain.
std::array<gait::FootPlacement, 2> feetAtStart(const StartPose& start, const gait::GaitLimits& L,
                                               const terrain::Terrain& terrain) {
  const Eigen::Vector2d mid = 0.5 * (L.p_PelvisLeftSole_xy + L.p_PelvisRightSole_xy);
  const double c = std::cos(start.yaw_rad), s = std::sin(start.yaw_rad);
  std::array<gait::FootPlacement, 2> feet;
  for (Side side : {Side::Left, Side::Right}) {
    const Eigen::Vector2d d = (side == Side::Left ? L.p_PelvisLeftSole_xy : L.p_PelvisRightSole_xy) - mid;
    gait::FootPlacement& f = feet[static_cast<std::size_t>(index(side))];
    f.x_m = start.x_m + c * d.x() - s * d.y();
    f.y_m = start.y_m + s * d.x() + c * d.y();
    f.z_m = terrain.groundHeight(f.x_m, f.y_m);
    f.yaw_rad = start.yaw_rad;
  }
  return feet;
}

gait::GaitLimits scenarioGaitLimits(const Scenario& scenario, const Model& planner_model) {
  gait::GaitLimits g = gait::gaitLimitsFromModel(planner_model, scenario.limit_factors);
  if (scenario.envelope_given) {
    const EnvelopeOverride& o = scenario.envelope;
    gait::CapabilityEnvelope& e = g.envelope;
    for (auto [value, out, scale] : {std::tuple{o.max_step_up_m, &e.max_step_up_m, 1.0},
                                     {o.max_step_down_m, &e.max_step_down_m, 1.0},
                                     {o.max_ramp_deg, &e.max_ramp_rad, M_PI / 180.0},
                                     {o.min_tread_m, &e.min_tread_m, 1.0},
                                     {o.min_overhead_clearance_m, &e.min_overhead_clearance_m, 1.0},
                                     {o.max_mean_zmp_error_m, &e.max_mean_zmp_error_m, 1.0}}) {
      if (std::isfinite(value)) *out = value * scale;
    }
    e.source += ", overridden by the scenario's envelope";
  }
  return g;
}

namespace {

// The robot profile of the scenario's robot; the default profile when the robot cannot be resolved
// here (loading the robot reports that).
RobotProfile scenarioRobotProfile(const Scenario& scenario) {
  try {
    return loadRobotProfile(resolveRobotUrdf(scenario.robot));
  } catch (const ModelError&) {
    return RobotProfile{};
  }
}

}  // namespace

gait::GaitOptions scenarioGaitOptions(const Scenario& scenario) {
  // The robot's terrain gait (its profile's terrain_gait, terrain_gait_options.hpp): the same gait
  // as the defaults on flat ground; `controller: {gait: ...}` overrides it.
  gait::GaitOptions o;
  if (scenario.controller.gait)
    o = *scenario.controller.gait == ClosedLoopGait::toe_roll_stairs ? gait::closedLoopToeRollStairsGaitOptions(scenario.robot)
                                                                     : gait::closedLoopGaitOptions(scenario.robot);
  else
    o = gait::closedLoopTerrainGaitOptions(scenario.robot);
  o.lqsi.dt_s = scenario.sim.control_period_s;
  return o;
}

control::ControllerOptions scenarioControllerOptions(const Scenario& scenario, std::optional<PatternGenerator> pattern_override,
                                                     const gait::FootstepPlan* walk) {
  control::ControllerOptions o;
  o.control_period_s = scenario.sim.control_period_s;
  o.zmp_feedback = scenario.controller.zmp_feedback;
  o.stabiliser = scenario.controller.stabiliser;
  // The L_z row and the stairs posture: the robot profile's terrain gait unless the scenario
  // overrides them (stairs_posture alone implies the row off). Where the profile keeps the row and
  // the scenario has no key, the controller chooses it per walk from the footholds
  // (ControllerOptions::angular_momentum_from_terrain).
  const ControllerSettings& c = scenario.controller;
  bool profile_row = true;
  if (walk != nullptr && !scenarioRobotProfile(scenario).angular_momentum_row_on_stairs) {
    try {
      profile_row = !gait::hasHighRiser(*walk, gait::gaitLimitsFromModel(loadRobot(scenario.robot), scenario.limit_factors));
    } catch (const ModelError&) {
      profile_row = true;
    }
  }
  const bool row = c.angular_momentum_task.value_or(c.stairs_posture.value_or(false) ? false : profile_row);
  o.angular_momentum_task = row;
  o.angular_momentum_from_terrain = row && !c.angular_momentum_task.has_value() && !c.stairs_posture.has_value();
  o.stairs_posture = c.stairs_posture.value_or(!row && !c.angular_momentum_task.has_value());
  o.pattern = pattern_override.value_or(scenario.controller.pattern);
  return o;
}

ScenarioWalk scenarioWalk(const Scenario& scenario, const gait::GaitLimits& limits, const Model* planner_model) {
  const std::string& where = scenario.source.empty() ? scenario.name : scenario.source;
  if (!scenario.plan && !scenario.route) throw ScenarioError(where + ": no plan or route to walk");
  ScenarioWalk w;
  gait::FootstepPlan& plan = w.plan;
  // Footsteps.
  try {
    if (scenario.route) {
      const auto feet = feetAtStart(scenario.start, limits, scenario.terrain);
      // A route without 'timing' or 'cog_height' walks with the robot's request defaults, as a
      // route request to the server does (requestWalkDefaults: profile, else derived from the leg).
      gait::PlanDefaults timing;
      gait::CogHeightSpec cog_height;
      if (!scenario.timing || !scenario.cog_height) {
        const GeneratorWalk d = requestWalkDefaults(scenarioRobotProfile(scenario).request, limits);
        timing = d.timing;
        cog_height.mode = gait::CogHeightMode::terrain;
        cog_height.height_m = d.cog_height_m;
      }
      if (scenario.timing) timing = *scenario.timing;
      if (scenario.cog_height) cog_height = *scenario.cog_height;
      plan = RoutePlanner(limits).planFootsteps(*scenario.route, feet, scenario.terrain, timing, cog_height);
      w.goal = scenario.route->waypoints.back();
    } else {
      plan = *scenario.plan;
      if (!plan.initial_left || !plan.initial_right) {
        const auto feet = scenario.start_given ? feetAtStart(scenario.start, limits, plan.terrain)
                                               : gait::initialFeet(plan, limits);
        plan.initial_left = feet[0];
        plan.initial_right = feet[1];
      }
      if (const auto v = envelopeViolation(limits.envelope, {*plan.initial_left, *plan.initial_right}, plan.steps,
                                           plan.terrain)) {
        throw ScenarioError(where + ": the footstep plan is outside the robot's capability envelope: " + v->message);
      }
    }
  } catch (const RouteError& e) {
    throw ScenarioError(where + ": " + e.what());
  }
  if (scenario.height_sweep) {
    const gait::SupportSchedule schedule(plan);
    const double ground = 0.5 * (plan.initial_left->z_m + plan.initial_right->z_m);
    plan.cog_height = heightSweepProfile(*scenario.height_sweep, schedule.intervals().front().t1_s,
                                         schedule.intervals().back().t0_s, ground);
  }
  // COG-height mode 'optimised': a profile from the database (cog_opt::resolveOptimisedHeight).
  try {
    if (plan.cog_height.mode == gait::CogHeightMode::optimised && plan.robot.empty()) plan.robot = limits.robot;
    plan = cog_opt::resolveOptimisedHeight(plan, limits);
  } catch (const gait::PlanError& e) {
    throw ScenarioError(where + ": " + e.what());
  }
  // Gait, within the joint velocity limits (velocity_timed_gait.hpp).
  std::unique_ptr<Model> loaded;
  if (planner_model == nullptr) {
    try {
      loaded = std::make_unique<Model>(loadRobot(scenario.robot));
    } catch (const std::exception& e) {
      throw ScenarioError(where + ": robot '" + scenario.robot + "': " + e.what());
    }
    planner_model = loaded.get();
  }
  try {
    const gait::GaitGenerator generator(limits, scenarioGaitOptions(scenario));
    VelocityTimedGaitOptions vo;
    vo.report_only = scenario.joint_velocity_limits == JointVelocityLimits::report;
    VelocityTimedGait timed =
        velocityTimedGait(*planner_model, generator, scenarioControllerOptions(scenario, std::nullopt, &plan), plan, vo);
    plan = std::move(timed.plan);
    w.gait = std::move(timed.gait);
    w.time_scale = timed.time_scale;
    w.timing_note = timed.summary(*planner_model);
  } catch (const gait::PlanError& e) {
    throw ScenarioError(where + ": the footstep plan is rejected: " + e.what());
  }
  if (!scenario.route) {
    const auto& last = w.gait.footholds.back();
    w.goal.x_m = 0.5 * (last[0].p.x() + last[1].p.x());
    w.goal.y_m = 0.5 * (last[0].p.y() + last[1].p.y());
  }
  if (scenario.expect.goal) w.goal = *scenario.expect.goal;
  return w;
}

sim::SimulatedRobotParams simulatedRobotParams(const Scenario& scenario, int solver_iterations) {
  sim::SimulatedRobotParams p;
  p.world.physics_dt_s = scenario.sim.physics_dt_s;
  p.world.terrain.friction = scenario.sim.friction;
  if (solver_iterations > 0) p.world.solver_iterations = solver_iterations;
  p.sensors.force_noise_N = scenario.sim.force_noise_N;
  p.sensors.torque_noise_Nm = scenario.sim.torque_noise_Nm;
  p.sensors.ft_cutoff_hz = scenario.sim.ft_cutoff_hz;
  p.sensors.seed = scenario.sim.sensor_seed;
  p.sensors.force_bias_N = scenario.sim.force_bias_N;
  p.sensors.torque_bias_Nm = scenario.sim.torque_bias_Nm;
  p.sensors.gyro_bias_rad_s = scenario.sim.gyro_bias_rad_s;
  p.sensors.accel_bias_m_s2 = scenario.sim.accel_bias_m_s2;
  p.sensors.imu_tilt_bias_rad = scenario.sim.imu_tilt_bias_rad;
  p.motors.command_delay_s = scenario.sim.motor_delay_s;
  p.motors.position_bias_rad = scenario.sim.encoder_bias_rad;
  p.control_period_s = scenario.sim.control_period_s;
  return p;
}

Pose startPelvisPose(const Model& model, const Eigen::VectorXd& q, const gait::GaitTrajectory& gait) {
  KinematicsData kin(model);
  const gait::GaitSample& s0 = gait.samples.front();
  forwardKinematicsFixedFoot(model, q, s0.stance, s0.sole(s0.stance), kin);
  return kin.X_WB[0];
}

ScenarioRun::ScenarioRun(const Scenario& scenario, const RunOptions& options)
    : scenario_(scenario), options_(options) {
  const std::string& where = scenario_.source.empty() ? scenario_.name : scenario_.source;
  try {
    true_model_ = std::make_unique<Model>(loadRobot(scenario_.robot));
  } catch (const std::exception& e) {
    throw ScenarioError(where + ": robot '" + scenario_.robot + "': " + e.what());
  }
  planner_model_ = std::make_unique<Model>(
      perturbMasses(*true_model_, scenario_.mass_error.fraction, scenario_.mass_error.seed));
  limits_ = scenarioGaitLimits(scenario_, *planner_model_);
  const gait::GaitLimits& limits = limits_;

  // Footsteps, COG height and gait (shared with the server's session).
  {
    ScenarioWalk w = scenarioWalk(scenario_, limits, planner_model_.get());
    timing_note_ = std::move(w.timing_note);
    plan_ = std::move(w.plan);
    gait_ = std::move(w.gait);
    goal_ = w.goal;
  }

  // Controller and the robot standing at the gait's first posture.
  const control::ControllerOptions copts = scenarioControllerOptions(scenario_, options_.pattern, &plan_);
  Eigen::VectorXd q0;
  try {
    q0 = control::WalkingController::initialPosture(*planner_model_, gait_, copts);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(where + ": " + e.what());
  }
  robot_ = std::make_unique<sim::SimulatedRobot>(*true_model_, plan_.terrain, simulatedRobotParams(scenario_), q0,
                                                 startPelvisPose(*true_model_, q0, gait_));
  controller_ = std::make_unique<control::WalkingController>(*planner_model_, copts);
  try {
    controller_->start(gait_, q0);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(where + ": " + e.what());
  }
  const int n = true_model_->nq();
  state_ = hw::JointState(n);
  command_ = hw::JointCommand(n);
  command_.q_target = q0;
  command_.kp = controller_->kp();
  command_.kd = controller_->kd();

  for (Side s : {Side::Left, Side::Right}) {
    for (std::size_t j = 0; j < kLegJoints.size(); ++j) {
      const std::size_t i = static_cast<std::size_t>(index(s)) * 6 + j;
      const int body = true_model_->legs[static_cast<std::size_t>(index(s))].body[static_cast<std::size_t>(kLegJoints[j])];
      leg_q_[i] = Model::qIndex(body);
      tracking_.joint[i] = true_model_->bodies[static_cast<std::size_t>(body)].joint_name;
    }
  }
  t_end_s_ = gait_.duration();
  {
    const auto& iv = gait_.schedule.intervals();
    t_steps_begin_s_ = iv.front().t1_s;
    t_steps_end_s_ = iv.size() > 1 ? iv.back().t0_s : iv.back().t1_s;
  }
  t_timeout_s_ = t_end_s_ + scenario_.sim.settle_s + options_.timeout_margin_s;
  if (options_.log) {
    log_.reserve(static_cast<std::size_t>(std::ceil(t_timeout_s_ / scenario_.sim.control_period_s)) + 16);
  }
}

ScenarioRun::~ScenarioRun() = default;

double ScenarioRun::time() const { return robot_->time(); }

bool ScenarioRun::step() {
  if (done_) return false;
  robot_->read(state_, sensors_);
  if (have_command_ && !completed_) {
    for (std::size_t i = 0; i < leg_q_.size(); ++i) {
      tracking_sum_[i] += std::abs(command_.q_target[leg_q_[i]] - state_.q[leg_q_[i]]);
    }
    ++tracking_.samples;
    // Knee torque (Table 7-5) of the cycle whose command was applied, by its gait sample.
    const double t = robot_->time();
    if (t <= t_end_s_ + 1e-9 && !gait_.samples.empty()) {
      const auto k = std::min(gait_.samples.size() - 1, static_cast<std::size_t>(std::lround(std::max(0.0, t) / gait_.dt_s)));
      const gait::GaitSample& g = gait_.samples[k];
      for (Side leg : {Side::Left, Side::Right}) {
        const double tau = std::abs(state_.tau[leg_q_[static_cast<std::size_t>(index(leg)) * 6 + 3]]);
        knee_sum_ += tau;
        ++knee_n_;
        if (t >= t_steps_begin_s_ - 1e-9 && t <= t_steps_end_s_ + 1e-9) {
          knee_steps_sum_ += tau;
          ++knee_steps_n_;
        }
        if (g.phase == gait::SupportPhase::ssp && leg != g.stance) {
          knee_swing_sum_ += tau;
          ++knee_swing_n_;
        } else {
          knee_support_sum_ += tau;
          ++knee_support_n_;
        }
      }
    }
  }
  if (!completed_) {
    controller_->update(state_, sensors_, command_);
    if (controller_->failed()) {
      done_ = true;
      return false;
    }
    if (scenario_.sim.motor_gain_scale != 1.0) {  // a servo-gain error of the motors (in place)
      command_.kp *= scenario_.sim.motor_gain_scale;
      command_.kd *= scenario_.sim.motor_gain_scale;
    }
    const control::CycleRecord& r = controller_->lastRecord();
    if (r.zmp_measured_valid) zmp_error_.add(r.p_WZmpRef, r.p_WZmpMeasured);
    if (options_.log) {
      CycleLog c;
      c.t_s = r.t_s;
      c.step = r.step;
      c.p_WCogPlanned = r.p_WCogPlanned;
      c.p_WCogCommanded = r.p_WCogCommanded;
      c.p_WCogEstimated = r.p_WCogEstimated;
      c.p_WCogBullet = robot_->world().cog_W();
      c.p_WZmpRef = r.p_WZmpRef;
      c.p_WZmpModel = r.p_WZmpModel;
      c.p_WZmpMeasured = r.p_WZmpMeasured;
      c.zmp_measured_valid = r.zmp_measured_valid;
      if (log_.size() < log_.capacity()) log_.push_back(c);
    }
    if (controller_->finished()) {
      completed_ = true;
      t_finished_s_ = robot_->time();
    }
  }
  robot_->write(command_);  // one control period of physics
  have_command_ = true;
  if (robot_->fallen()) done_ = true;
  if (completed_ && robot_->time() >= t_finished_s_ + scenario_.sim.settle_s - 1e-9) done_ = true;
  if (robot_->time() >= t_timeout_s_) done_ = true;
  return !done_;
}

void ScenarioRun::runToEnd() {
  while (step()) {
  }
}

Eigen::Vector2d ScenarioRun::feetMiddle(double* heading_rad) const {
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  double sx = 0.0, sy = 0.0;
  for (Side s : {Side::Left, Side::Right}) {
    const Leg& leg = true_model_->legs[static_cast<std::size_t>(index(s))];
    const Frame& f = true_model_->frames[static_cast<std::size_t>(leg.sole_frame)];
    const Pose X_WS = robot_->world().bodyPose(f.body) * f.X_BF;
    sum += X_WS.p.head<2>();
    sx += X_WS.R(0, 0);
    sy += X_WS.R(1, 0);
  }
  if (heading_rad) *heading_rad = std::atan2(sy, sx);
  return 0.5 * sum;
}

RunOutcome ScenarioRun::outcome() const {
  RunOutcome o;
  if (robot_->fallen()) {
    const sim::FallReport& f = *robot_->fallDetector().report();
    o.fell = true;
    char buf[256];
    if (f.reason == sim::FallReport::Reason::LinkContact) {
      std::snprintf(buf, sizeof buf, "t = %.3f s: link '%s' touched '%s'", f.t_s, f.link.c_str(), f.terrain_id.c_str());
    } else {
      std::snprintf(buf, sizeof buf, "t = %.3f s: the pelvis dropped to %.3f m above the ground", f.t_s,
                    f.pelvis_height_m);
    }
    // Where in the walk, in the user's terms, and what to change (walk_context.hpp). The fall
    // starts before it is detected: the step of 0.3 s earlier.
    const double t_cause = std::max(0.0, f.t_s - 0.3);
    o.fall_description = std::string(buf) + " during " + walkContext(gait_, plan_, plan_.terrain, limits_, t_cause) +
                         "; " + walkAdvice(gait_, plan_, limits_, t_cause);
  }
  o.completed = completed_;
  o.controller_failed = controller_->failed();
  o.controller_error = controller_->error();
  if (o.controller_failed) {
    const double t_cause = robot_->time();
    o.controller_error += " during " + walkContext(gait_, plan_, plan_.terrain, limits_, t_cause) + "; " +
                          walkAdvice(gait_, plan_, limits_, t_cause);
  }
  o.timed_out = done_ && !completed_ && !o.fell && !o.controller_failed;
  o.goal = goal_;
  o.final_feet_middle = feetMiddle(&o.final_heading_rad);
  o.zmp_error = zmp_error_;
  o.sim_time_s = robot_->time();
  return o;
}

JointTracking ScenarioRun::jointTracking() const {
  JointTracking t = tracking_;
  for (std::size_t i = 0; i < t.mean_abs_error_rad.size(); ++i) {
    t.mean_abs_error_rad[i] = t.samples > 0 ? tracking_sum_[i] / t.samples : 0.0;
  }
  return t;
}

KneeTorque ScenarioRun::kneeTorque() const {
  auto mean = [](double sum, int n) { return n > 0 ? sum / n : 0.0; };
  KneeTorque k;
  k.mean_abs_Nm = mean(knee_sum_, knee_n_);
  k.mean_abs_steps_Nm = mean(knee_steps_sum_, knee_steps_n_);
  k.mean_abs_support_Nm = mean(knee_support_sum_, knee_support_n_);
  k.mean_abs_swing_Nm = mean(knee_swing_sum_, knee_swing_n_);
  k.samples = knee_n_ / 2;
  return k;
}

double ScenarioRun::maxCogZAccel_mps2() const {
  double m = 0.0;
  for (const gait::GaitSample& s : gait_.samples) m = std::max(m, std::abs(s.a_WCog.z()));
  return m;
}

double ScenarioRun::plannerMassRatio() const { return planner_model_->total_mass_kg / true_model_->total_mass_kg; }

}  // namespace walk::scenario
