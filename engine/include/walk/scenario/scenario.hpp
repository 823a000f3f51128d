// A scenario (issue 5): a robot, its terrain, where it starts, what it is asked to walk (a
// footstep plan or a route of waypoints with headings), the timing and COG-height options, an
// optional planner-model mass error, and the expectations a run is checked against.
// Format: docs/SCENARIOS.md; files: scenarios/*.yaml.
#pragma once

#include <cstdint>
#include <array>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "walk/gait/footstep_plan.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/lqsi/pattern_generator.hpp"
#include "walk/model/robot_envelope.hpp"
#include "walk/terrain/terrain.hpp"

namespace walk::scenario {

// A rejected scenario file: what() names the file, the field and the value, e.g.
// "scenarios/x.yaml: expect: field 'goal_tolerance_m' = -0.1 must be positive".
struct ScenarioError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Where the robot stands at t = 0: the middle of its feet (x, y) on the terrain and its heading.
struct StartPose {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
};

// A waypoint of a route: the middle of the feet on arrival and the heading there.
struct Waypoint {
  double x_m = 0.0, y_m = 0.0, yaw_rad = 0.0;
};

// Step limits of the route planner; a negative value means "the robot's default"
// (route_planner.hpp, RoutePlannerOptions).
struct RouteLimits {
  double step_length_m = -1.0;   // forward, sole to sole along the heading
  double back_step_m = -1.0;     // backward
  double side_step_m = -1.0;     // sideways change of the feet's middle per step
  double turn_step_rad = -1.0;   // heading change per step
  double foot_separation_m = -1.0;  // nominal sole-to-sole distance across the heading
  // Footholds keep the sole this far from a terrain edge: the sole rectangle grown by it must lie
  // on the foot's support plane too (a heel exactly on a block's edge lands on the edge when the
  // swing foot lags its target by a few millimetres). < 0: RoutePlannerOptions::edge_margin_m.
  double edge_margin_m = -1.0;
};

struct Route {
  std::vector<Waypoint> waypoints;  // visited in order after the start pose; non-empty
  RouteLimits limits;
  // Turn to face the direction of travel before a segment longer than this and back to the
  // waypoint's heading after it; shorter segments are walked sideways / backwards.
  double face_travel_min_m = 0.15;
};

// (4-59): c_z(t) = h0 + A sin(w t) above the ground, approximated by 9th-degree blends between
// its extremes (the profile mode of the gait) whose largest |c_z''| equals max_accel_mps2 = A w^2.
struct HeightSweep {
  double mean_height_m = 0.0;      // h0 above the initial ground
  double amplitude_m = 0.0;        // A
  double max_accel_mps2 = 0.0;     // A w^2
  double start_s = -1.0;           // when the oscillation begins (<0: at the end of the initial DSP)
};

using lqsi::PatternGenerator;  // lqsi or preview in a scenario (the closed loop's two)

enum class ClosedLoopGait { closed_loop, toe_roll_stairs };

struct ControllerSettings {
  bool zmp_feedback = true;
  bool stabiliser = true;
  PatternGenerator pattern = PatternGenerator::lqsi;  // preview: the constant-height cart-table servo (section 4.3)
  // Overrides of the robot profile's terrain gait (RobotProfile::angular_momentum_row, toe_roll;
  // docs/SCENARIOS.md "Overrides"); unset: the profile's choice, which no shipped scenario changes.
  // `angular_momentum_task`: the L_z row of (3-39) in the controller's IK.
  std::optional<bool> angular_momentum_task;
  // `stairs_posture`: fingers locked and the offline stairs plans' posture objective in the
  // controller's IK (ControllerOptions::stairs_posture; needs the L_z row off). Unset: on exactly
  // when the L_z row is off.
  std::optional<bool> stairs_posture;
  // `gait: closed_loop | toe_roll_stairs`: the closed-loop gait preset (terrain_gait_options.hpp).
  std::optional<ClosedLoopGait> gait;
};

struct SimSettings {
  double physics_dt_s = 0.001;
  double control_period_s = 0.005;
  double force_noise_N = 0.0, torque_noise_Nm = 0.0, ft_cutoff_hz = 0.0;
  unsigned sensor_seed = 7;
  double settle_s = 1.0;  // simulated after the gait ends before the goal is measured
  // Perturbations of the simulated robot (campaigns, issue 21): the terrain's friction
  // coefficient (Bullet multiplies it with the robot's 1.0) and a factor on the servo gains the
  // motors apply (kp and kd of every joint command).
  double friction = 0.8;
  double motor_gain_scale = 1.0;
  // A pure transport delay of the joint commands (sim::MotorParams::command_delay_s; a whole
  // number of physics steps) and sensor offsets (sim::SensorParams, sim::MotorParams): per joint
  // on the encoders (size nq, checked when the robot is built; empty = none), per foot on the
  // F/T sensors (index 0 left, 1 right), on the IMU's rates, specific force and orientation.
  double motor_delay_s = 0.0;
  Eigen::VectorXd encoder_bias_rad;
  std::array<Eigen::Vector3d, 2> force_bias_N{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  std::array<Eigen::Vector3d, 2> torque_bias_Nm{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  Eigen::Vector3d gyro_bias_rad_s = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_m_s2 = Eigen::Vector3d::Zero();
  Eigen::Vector3d imu_tilt_bias_rad = Eigen::Vector3d::Zero();
};

// The planner's model masses (and inertias) scaled by 1 + u, u uniform in [-fraction, fraction]
// per link with a fixed seed; Bullet keeps the URDF's masses.
struct MassError {
  double fraction = 0.0;
  unsigned seed = 1;
};

struct Expectations {
  std::optional<Waypoint> goal;     // unset: the plan's final feet middle or the last waypoint
  double goal_tolerance_m = 0.05;   // horizontal distance of the final feet middle from the goal
  bool no_fall = true;
  bool complete = true;             // the controller executes the whole gait (no IK failure)
  std::optional<double> max_mean_zmp_error_m;  // mean |measured ZMP - reference| (xy)
  std::optional<double> max_zmp_error_m;       // largest |measured ZMP - reference| (xy)
};

// `envelope:` overrides of the robot's capability envelope (gait::CapabilityEnvelope; NaN keeps the
// robot's value), for studies of the envelope itself (walk-sim campaign's envelope measurement).
// ScenarioRun applies them; the server's session uses the robot's envelope.
using EnvelopeOverride = RobotEnvelopeProfile;

// What a walk does when a leg joint would move faster than its URDF velocity limit
// (velocity_timed_gait.hpp): `retime` the steps (or refuse the walk naming the joint), or `report`
// it (measured once, named in the report's timing.joint_velocity, walked as requested).
enum class JointVelocityLimits : std::uint8_t { retime, report };

struct Scenario {
  std::string name;          // `name:` or the file's stem
  std::string description;
  std::string source;        // file path ("" when parsed from text)
  std::string robot;         // "small", "adult"
  terrain::Terrain terrain;
  StartPose start;
  bool start_given = false;  // `start:` present (else from the plan's initial feet)
  // Exactly one of plan / route. A plan's terrain is replaced by the scenario's terrain when
  // the scenario has one.
  std::optional<gait::FootstepPlan> plan;
  std::optional<Route> route;
  // Timing and COG height: for a route the whole specification, for a plan overrides of its
  // defaults / cog_height (set fields only).
  std::optional<gait::PlanDefaults> timing;
  std::optional<gait::CogHeightSpec> cog_height;
  std::optional<HeightSweep> height_sweep;  // replaces the COG height by (4-59)
  ControllerSettings controller;
  SimSettings sim;
  MassError mass_error;
  // `gait_limits:` overrides of the factors the gait's limits are derived with (gait_limits.hpp;
  // reject_leg_extension_fraction, max_leg_extension_fraction), for studies of the limits
  // themselves (the leg-reach check, docs/COG_HEIGHT_OPT.md). ScenarioRun applies them; the
  // server's session uses the defaults.
  gait::GaitLimitFactors limit_factors;
  bool limit_factors_given = false;
  EnvelopeOverride envelope;
  bool envelope_given = false;
  Expectations expect;
  JointVelocityLimits joint_velocity_limits = JointVelocityLimits::retime;  // `joint_velocity_limits:`
};

// Parses scenario YAML. `where` names the source in errors (a path or "<inline>"); base_dir
// resolves plan_file and terrain_file. Throws ScenarioError (also for errors of the embedded
// footstep plan and terrain, prefixed with the file and the field).
Scenario parseScenario(const std::string& yaml_text, const std::string& where = "<inline>",
                       const std::string& base_dir = ".");
Scenario loadScenario(const std::string& path);

// Every scenarios/*.yaml of a folder, sorted by file name.
std::vector<std::string> listScenarioFiles(const std::string& dir);

// The folder of the shipped scenarios (walk::dataDir() + "/scenarios").
std::string scenarioDir();

// The COG-height profile knots of a height sweep (4-59) for a schedule whose walking part spans
// [walk_start_s, walk_end_s] and whose initial ground is ground_z_m: the extremes h0 +- A joined
// by blends of duration sqrt(2 A s''_max / a_max) (s''_max = 9.372 of the 9th-degree blend), a
// quarter blend from and back to h0 at either end. Throws ScenarioError for non-positive values.
gait::CogHeightSpec heightSweepProfile(const HeightSweep& sweep, double walk_start_s, double walk_end_s,
                                       double ground_z_m);

}  // namespace walk::scenario
