// One scenario run in Bullet, stepped control cycle by control cycle (the headless runner and the
// server both drive it): the robot's true model in the simulated robot (sim::SimulatedRobot:
// world, simulated motors, sensors, fall detection, SimRunner; the same rig as the server's
// session), the planner's model (optionally with mass error) in the gait and the WalkingController.
//
// Construction: resolves the footsteps (the scenario's plan, or the RoutePlanner over the
// terrain from the start pose), applies a height sweep (4-59), generates the gait
// (GaitGenerator), solves the posture of the gait's first sample (WalkingController::
// initialPosture) and places the robot there with its soles on the gait's initial footholds,
// then starts the controller. step() runs one cycle through hw::RobotInterface: robot.read (joints,
// sensors) -> controller.update -> robot.write (one control period of physics); after the gait the last command is held for
// SimSettings::settle_s. The run ends at a fall, a controller failure, or the end of settling.
// step() does not allocate (the log is reserved for the whole run).
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "walk/control/walking_controller.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/scenario/expectations.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/sim/simulated_robot.hpp"

namespace walk::scenario {

// The feet beside each other at the robot's zero-posture sole offsets around `start`, at the
// terrain's ground height (the start placement of a scenario and of the server's session).
std::array<gait::FootPlacement, 2> feetAtStart(const StartPose& start, const gait::GaitLimits& L,
                                               const terrain::Terrain& terrain);

// The walk of a scenario as both ScenarioRun and the server's session (server/src/session.cpp)
// start it, so that a scenario walked over DDS is the same simulation as in walk-sim:
//   - footsteps: the scenario's plan (its initial feet, else feetAtStart / gait::initialFeet), or
//     the RoutePlanner's from feetAtStart over the scenario's terrain;
//   - a height sweep's c_z profile (4-59) and the 'optimised' COG height resolved;
//   - the gait: GaitGenerator with scenarioGaitOptions();
//   - the goal: the last waypoint, the middle of the gait's final footholds, or expect.goal.
//   - the joint velocity limits: the gait planned through velocityTimedGait with the
//     controller's planned-motion IK on `planner_model` (loaded from scenario.robot when null):
//     the steps in which a joint would be too fast are slowed (plan holds their new timing), or
//     the scenario is refused naming the joint and the sample.
struct ScenarioWalk {
  gait::FootstepPlan plan;
  gait::GaitTrajectory gait;
  Waypoint goal;
  // The velocity check: "" when walked as requested; the re-timing (VelocityTimedGait::summary)
  // or why the speeds were not measured.
  std::string timing_note;
  double time_scale = 1.0;  // the walk's duration over the requested one
};
// Throws ScenarioError naming the scenario (route, footstep plan or gait rejected, a joint too fast).
ScenarioWalk scenarioWalk(const Scenario& scenario, const gait::GaitLimits& limits, const Model* planner_model = nullptr);
// The planner's gait limits of a scenario (its `gait_limits:` factors applied).
gait::GaitLimits scenarioGaitLimits(const Scenario& scenario, const Model& planner_model);
// The gait options of a closed-loop walk: the scenario's preset (`controller: {gait: ...}`,
// gait::closedLoopGaitOptions by default) at the control period.
gait::GaitOptions scenarioGaitOptions(const Scenario& scenario);
// The controller options from the scenario's `controller:` and `sim:` keys (pattern overridable)
// and the robot profile's terrain gait for `walk` (its footholds: the L_z row off over stairs when
// the profile says so, gait::hasHighRiser; no walk: the scenario's own plan is not known, the row
// stays unless the scenario switches it off).
control::ControllerOptions scenarioControllerOptions(const Scenario& scenario,
                                                     std::optional<PatternGenerator> pattern_override = std::nullopt,
                                                     const gait::FootstepPlan* walk = nullptr);
// The simulated robot of a scenario (its `sim:` keys: physics step, sensor noise and filter, the
// control period); solver_iterations > 0 replaces the world's default (the server's CAN backend).
sim::SimulatedRobotParams simulatedRobotParams(const Scenario& scenario, int solver_iterations = 0);
// The pelvis pose that puts the stance sole of the gait's first sample on its foothold with the
// joints at q (forwardKinematicsFixedFoot): where the robot is placed at the start.
Pose startPelvisPose(const Model& model, const Eigen::VectorXd& q, const gait::GaitTrajectory& gait);

// One logged control cycle (plots, reports).
struct CycleLog {
  double t_s = 0.0;
  int step = -1;
  Eigen::Vector3d p_WCogPlanned, p_WCogCommanded, p_WCogEstimated, p_WCogBullet;
  Eigen::Vector3d p_WZmpRef, p_WZmpModel, p_WZmpMeasured;
  bool zmp_measured_valid = false;
};

// Mean absolute joint tracking error |q_target - q| per leg joint over the walk (Table 7-4).
struct JointTracking {
  std::array<std::string, 12> joint;     // l_hip_yaw .. l_ankle_roll, r_hip_yaw .. r_ankle_roll
  std::array<double, 12> mean_abs_error_rad{};
  int samples = 0;
};

// Mean absolute knee torque of both knees (Table 7-5), as the simulated motors measure it
// (hw::JointState::tau of motors.read), over the cycles of the gait (settling excluded).
struct KneeTorque {
  double mean_abs_Nm = 0.0;          // both knees, every cycle of the gait ("whole period")
  double mean_abs_steps_Nm = 0.0;    // both knees, from the first lift-off to the last touch-down's DSP end
  double mean_abs_support_Nm = 0.0;  // a knee while its leg supports (SSP stance leg, both in DSP)
  double mean_abs_swing_Nm = 0.0;    // the swing leg's knee in SSP
  int samples = 0;                   // cycles (each counts both knees)
};

struct RunOptions {
  // Extra simulated time beyond the gait and settle_s before the run is stopped as timed out.
  double timeout_margin_s = 5.0;
  // Overrides of the scenario's controller settings (height sweep: the pattern).
  std::optional<PatternGenerator> pattern;
  bool log = true;  // keep the per-cycle log
};

class ScenarioRun {
 public:
  // Throws ScenarioError (footstep plan, route or gait rejected, naming the scenario) or the
  // controller's std::invalid_argument.
  explicit ScenarioRun(const Scenario& scenario, const RunOptions& options = {});
  ~ScenarioRun();
  ScenarioRun(const ScenarioRun&) = delete;
  ScenarioRun& operator=(const ScenarioRun&) = delete;

  // One control cycle; returns false once the run has ended (then it does nothing).
  bool step();
  // Steps until the end.
  void runToEnd();
  bool done() const { return done_; }

  // What was measured so far (final feet middle: now).
  RunOutcome outcome() const;
  Verdict verdict() const { return checkExpectations(scenario_.expect, outcome()); }

  const Scenario& scenario() const { return scenario_; }
  const gait::FootstepPlan& plan() const { return plan_; }
  const gait::GaitTrajectory& gait() const { return gait_; }
  // The joint velocity check before the walk (ScenarioWalk::timing_note): "" when walked as requested.
  const std::string& timingNote() const { return timing_note_; }
  const std::vector<CycleLog>& log() const { return log_; }
  JointTracking jointTracking() const;
  KneeTorque kneeTorque() const;
  const control::WalkingController& controller() const { return *controller_; }
  const hw::JointCommand& lastCommand() const { return command_; }  // the joint targets of the last cycle
  sim::World& world() { return robot_->world(); }
  const sim::SimulatedRobot& robot() const { return *robot_; }
  const Model& trueModel() const { return *true_model_; }
  const Model& plannerModel() const { return *planner_model_; }
  Waypoint goal() const { return goal_; }
  double time() const;
  // Largest |c_z''| of the gait (the height sweep's actual max COG acceleration).
  double maxCogZAccel_mps2() const;
  // Total mass of the planner's model over the true one.
  double plannerMassRatio() const;

 private:
  Eigen::Vector2d feetMiddle(double* heading_rad) const;

  Scenario scenario_;
  RunOptions options_;
  std::unique_ptr<Model> true_model_, planner_model_;
  gait::FootstepPlan plan_;
  gait::GaitTrajectory gait_;
  std::string timing_note_;
  gait::GaitLimits limits_;  // the planner model's (fall and stop reasons)
  Waypoint goal_;
  std::unique_ptr<sim::SimulatedRobot> robot_;
  std::unique_ptr<control::WalkingController> controller_;
  hw::JointState state_;
  hw::SensorReadings sensors_;
  hw::JointCommand command_;
  std::vector<CycleLog> log_;
  JointTracking tracking_;  // names and sample count; the sums are in tracking_sum_
  std::array<double, 12> tracking_sum_{};
  std::array<int, 12> leg_q_{};
  // Knee torque sums (KneeTorque): |tau| of both knees over all, steps, support, swing cycles.
  double knee_sum_ = 0.0, knee_steps_sum_ = 0.0, knee_support_sum_ = 0.0, knee_swing_sum_ = 0.0;
  int knee_n_ = 0, knee_steps_n_ = 0, knee_support_n_ = 0, knee_swing_n_ = 0;
  double t_steps_begin_s_ = 0.0, t_steps_end_s_ = 0.0;
  ZmpErrorStats zmp_error_;
  bool done_ = false, completed_ = false, have_command_ = false;
  double t_end_s_ = 0.0, t_timeout_s_ = 0.0, t_finished_s_ = -1.0;
};

}  // namespace walk::scenario
