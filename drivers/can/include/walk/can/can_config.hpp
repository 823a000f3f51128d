#pragma once
// A robot's CAN configuration (YAML, format in docs/CAN.md): the control period, the drive mode,
// heartbeat timing, and several buses, each with its joints (joint name -> node id) and the motor
// behind each joint (DC motor + gearbox + encoder, section 7.2.2), the node's PID gains and limits.
//
//   robot: small
//   control_period_s: 0.005
//   mode: csp                      # csp (cyclic synchronous position) | ip (interpolated, 0x60C4 FIFO of 4)
//   csp_interpolation: cubic       # cubic (Hermite through set-points and velocity offsets) | linear
//   command_gains: false           # false: the drives keep the configuration's gains; true: the
//                                  # controller's kp, kd (JointCommand) go to the nodes by SDO
//   heartbeat_period_s: 0.05       # producer time written to 0x1017 of every node
//   heartbeat_timeout_factor: 2.0  # consumer time = factor x producer time (alarm within 3 periods)
//   max_bus_load: 0.8
//   plant_solver_iterations: 15    # the emulated robot (BulletJointPlant): Bullet solver iterations
//                                  # its stiff reflected-rotor-inertia rows need (10 do not converge)
//   log: {max_file_bytes: 20000000, max_file_s: 0, keep_files: 4, only_while_walking: false}
//                                  # candump log limits (candump_log.hpp), when a log path is given
//   defaults: {motor: {...}, gains: {kp: .., ki: .., kd: ..}, following_error_rad: 0.2}
//   buses:
//     - {name: left_leg, interface: can0, bitrate_bps: 1000000,
//        joints: [{joint: l_hip_yaw, node: 1, motor: {...}}, ...]}
#include <string>
#include <vector>

#include "walk/can/candump_log.hpp"
#include "walk/model/model.hpp"

namespace walk::can {

enum class DriveMode { CyclicSyncPosition, InterpolatedPosition };
enum class CspInterpolation { Linear, Cubic };

struct MotorModelParams {
  double gear_ratio = 200.0;
  double efficiency = 0.7;                 // gearbox efficiency (motor -> joint)
  double kt_Nm_per_A = 0.008;              // torque constant = back-EMF constant [V s/rad]
  double resistance_ohm = 3.0;
  double supply_V = 12.0;
  double rotor_inertia_kgm2 = 5e-7;        // at the motor shaft
  double load_inertia_kgm2 = 0.0;          // extra inertia at the joint (the load torque carries the rest)
  double viscous_Nms_per_rad = 0.02;       // at the joint
  double coulomb_Nm = 0.03;                // at the joint
  int encoder_counts_per_rev = 2048;       // quadrature counts per motor revolution
  double current_limit_A = 4.0;            // over-current fault when exceeded for over_current_time_s
  double over_current_time_s = 0.01;
  double countsPerRad() const;             // at the joint
  double ratedTorqueNm() const;            // stall torque at the joint: eta N kt V / R
  double driveInertiaKgm2() const;         // at the joint: N^2 rotor_inertia + load_inertia
};

struct PidGains {
  double kp = 60.0;   // N m/rad
  double ki = 300.0;  // N m/(rad s)
  double kd = 0.6;    // N m s/rad
};

// Gains chosen from the inertia the joint's drive moves (YAML gains: {bandwidth_hz, damping_ratio,
// integral_ratio} instead of kp, ki, kd): J = N^2 J_rotor + load_inertia + link inertia (the
// model's subtree about the joint axis, zero posture; resolveJoints), w = 2 pi bandwidth_hz,
//   kp = J w^2,  kd = 2 damping_ratio J w,  ki = integral_ratio kp w.
// The loop J s^3 + kd s^2 + kp s + ki is stable iff kd kp > J ki (Routh), i.e.
// integral_ratio < 2 damping_ratio; ki is kept only with a margin of 2 (integral_ratio <=
// damping_ratio), else set to 0 (PD).
struct GainTuning {
  bool from_inertia = false;
  double bandwidth_hz = 25.0;
  double damping_ratio = 1.0;
  double integral_ratio = 0.25;
};

struct JointCanConfig {
  std::string joint;
  int node = 0;
  int q_index = -1;              // in the model's configuration order (resolveJoints)
  MotorModelParams motor;
  PidGains gains;
  GainTuning tuning;
  double link_inertia_kgm2 = 0.0;  // the model's subtree about the joint axis (resolveJoints)
  double following_error_rad = 0.2;
  double following_error_time_s = 0.02;
  double q_min_rad = -3.14, q_max_rad = 3.14;  // software limits (from the model by resolveJoints)
  double home_switch_rad = 0.0;  // where the mechanism's home switch sits (emulator, homing)
};

struct BusConfig {
  std::string name;
  std::string interface;         // SocketCAN interface tried first (e.g. can0)
  double bitrate_bps = 1e6;
  std::vector<JointCanConfig> joints;
};

struct CanConfig {
  std::string robot;
  double control_period_s = 0.005;
  DriveMode mode = DriveMode::CyclicSyncPosition;
  CspInterpolation interpolation = CspInterpolation::Linear;
  bool command_gains = true;              // the controller's kp, kd replace the drives' gains
  int ip_buffer_size = 4;                 // 0x60C4 sub 2: the dissertation's FIFO of 4 future setpoints
  double heartbeat_period_s = 0.05;
  double heartbeat_timeout_factor = 2.0;
  double max_bus_load = 0.8;
  // Bullet solver iterations of the world the emulated nodes drive (BulletJointPlant: a stiff
  // reflected-rotor-inertia row per joint; 10 do not converge on them). Used by the server's CAN
  // backend and the hardware-in-the-loop tests; a real robot's drives ignore it.
  int plant_solver_iterations = 30;
  double status_event_rate_hz = 10.0;     // budget of event TPDO2 (statusword) per node (inhibit time)
  double sdo_budget_frames_per_s = 200.0; // budget for SDO traffic per bus (request + response = 2)
  CandumpLogLimits log;                   // size / time rotation of the candump log
  std::vector<BusConfig> buses;
  int numJoints() const;
};

// Throws std::invalid_argument naming the field (and bus / joint) that is wrong.
CanConfig parseCanConfig(const std::string& yaml_text);
CanConfig loadCanConfig(const std::string& path);

// The gains of a GainTuning (from_inertia) for a joint whose total inertia is J_kgm2.
PidGains gainsFromInertia(const GainTuning& t, double J_kgm2);
// Inertia of the model's subtree below joint body `body` about its axis, at the zero posture.
double subtreeInertiaAboutAxis(const Model& model, int body);

// Fills q_index, the software limits and link_inertia_kgm2 of every joint from the model, and the
// gains of joints tuned from their inertia; throws
// std::invalid_argument for an unknown joint, a joint on two buses, or a model joint on no bus
// when `require_all` is set.
void resolveJoints(CanConfig& config, const Model& model, bool require_all = true);

// A configuration with `n_joints` joints named j0.. on one bus (nodes 1..n), for bus arithmetic.
CanConfig uniformConfig(int n_joints, double rate_hz, double bitrate_bps = 1e6);

}  // namespace walk::can
