#pragma once
// The server's motor backends (SessionOptions::motor_backend, walk-server --motors sim|can): the
// hw::RobotInterface the session's control loop drives (robot_interface.hpp).
//   sim  the simulated robot itself (walk::sim::SimulatedRobot: SimulatedMotors + SimRunner, the
//        joint servo inside Bullet).
//   can  CanRobot: the joints are walk::can::CanMotors, i.e. RPDO1 +
//        SYNC per control period over the user-space CAN bus (one BusHub per bus of the robot's CAN
//        configuration) to the motor-node emulator (Fig. 7-4 nodes, PID at 5 kHz), whose nodes
//        drive the Bullet robot (walk::can::BulletJointPlant); the encoders come back in TPDO1 and
//        the controller estimates the COG from them (Fig. 7-13, CogEstimator).
//
// Lockstep: the hubs and the emulator run in threads of the server process; the emulator advances
// the world by one control period (5 physics steps of 1 ms, each after 5 PID ticks of every node)
// only when every bus has had its SYNC, so a walk gives the same numbers on every run. The control
// thread touches the world only between the TPDO1s of one SYNC and the next SYNC.
//
// Faults (docs/CAN.md): any alarm of CanMotors (heartbeat lost, EMCY, drive fault) latches a
// following safe stop (can_motors.hpp): the commands keep going to the drives. write() records the
// change (lastChange() == raised, the alarm text naming bus, node, joint and cause); the session
// raises an alarm and decides: walking, the controller is told to stop (abort: the step in
// progress finishes, double support, queue cleared) and the healthy joints follow it until it has
// finished, then holdSafeStop(last_command) holds every joint at the controller's final standing
// command; standing (or paused), at once holdSafeStop(last_command): the posture the servos held;
// fallen, holdSafeStop(measured).
// The faulted joint itself is limp whatever is sent (a lost node's motor is unpowered, a drive in
// Fault has its H-bridge off). When nothing is left to report (a lost node has booted and is
// enabled again, a silent one speaks again, an EMCY cause has gone and the fault reset was
// accepted) and the safe stop holds, the backend releases it by itself (recovered).
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Core>

#include "walk/can/can_config.hpp"
#include "walk/can/can_motors.hpp"
#include "walk/can/motor_node.hpp"
#include "walk/hw/motor_interface.hpp"
#include "walk/hw/robot_interface.hpp"
#include "walk/model/model.hpp"

namespace walk::sim {
class SimulatedRobot;
}  // namespace walk::sim

namespace walk::can {
class BusHub;
class NodeEmulator;
class CanMotors;
class BulletJointPlant;
}  // namespace walk::can

namespace walk::server {

enum class MotorBackendKind { sim, can };
// "sim" | "can"; throws std::invalid_argument naming the value.
MotorBackendKind parseMotorBackend(const std::string& name);
const char* motorBackendName(MotorBackendKind kind);

// A fault the `can` backend injects into the emulated node of `joint` start_s after the first walk
// began (the first cycle whose set-points move; simulated time, so a lockstep run repeats it) and
// clears end_s after it (< 0: never): "JOINT=KIND@START[:END]", KIND over-current |
// following-error | lost | silence (as walk-can-emulator --fault).
struct CanFaultSpec {
  std::string joint;
  can::NodeFault fault = can::NodeFault::None;
  double start_s = 0.0;
  double end_s = -1.0;
};
// Throws std::invalid_argument naming the spec and what is wrong in it.
CanFaultSpec parseCanFault(const std::string& spec);

struct MotorBackendOptions {
  MotorBackendKind kind = MotorBackendKind::sim;
  std::string can_config;                // CAN configuration YAML; empty: clients/can_tools/config/<model>.yaml
  std::string can_log;                   // candump -l log of all buses ("" = none)
  // Overrides of the CAN configuration's `log:` limits (negative: the configuration's value).
  double can_log_max_bytes = -1.0;       // rotate at this size (0: no size limit)
  double can_log_max_s = -1.0;           // rotate after this span of frames (0: no time limit)
  int can_log_keep = -1;                 // rotated files kept
  int can_log_walking_only = -1;         // 1: log only while walking (and 1 s after, and in a safe stop)
  std::string can_report;                // per-joint tracking error CSV, written when the backend closes ("" = none)
  std::vector<CanFaultSpec> can_faults;  // injected in lockstep at simulated times
  // SCHED_FIFO priority of the `can` backend's hub and emulator threads (0: the normal scheduler).
  // The server gives them its real-time loop's priority on the real-time clock: the emulated drives
  // stand in for hardware that runs beside the host, and the control thread waits for their
  // answers every cycle (on the normal scheduler a busy machine delayed them into overruns).
  int thread_fifo_priority = 0;
};

// Bullet solver iterations the backend needs: sim 10; can the CAN configuration's
// plant_solver_iterations (the emulated robot adds a stiff reflected-rotor-inertia row on every
// joint, which 10 iterations do not converge; docs/CAN.md). Throws std::runtime_error naming the
// configuration file when it cannot be read.
int physicsSolverIterations(const MotorBackendOptions& options, const std::string& model_name);

// Per joint: mean and max |encoder after a SYNC - set-point sent with it| over the cycles in which
// the set-points moved (a walk), in the model's configuration order (Table 7-4).
struct TrackingStats {
  std::vector<std::string> joints;
  Eigen::VectorXd sum_rad, max_rad;
  long long samples = 0;
  Eigen::VectorXd mean_rad() const { return samples > 0 ? Eigen::VectorXd(sum_rad / static_cast<double>(samples)) : sum_rad; }
};
// Writes "joint,mean_abs_error_deg,max_abs_error_deg,samples" lines; throws std::runtime_error naming the path.
void writeTrackingCsv(const std::string& path, const TrackingStats& stats);

class CanRobot final : public hw::RobotInterface {
 public:
  // Loads and resolves the CAN configuration against `model` (its control period must equal
  // control_period_s and the physics step must divide it), checks the bus loads (refused above
  // the limit with the numbers), starts one hub per bus and the emulator, whose nodes drive the
  // world of `plant` (its sensors and fall detector sampled per physics step). hold.kp / hold.kd:
  // the controller's servo gains, which replace the configuration's.
  // Then the bring-up with the robot held (physics not stepped): NMT, SDO configuration, CiA 402
  // enabling, hold cycles of `hold` until the gains have reached every node by SDO; then the
  // physics runs. Throws std::runtime_error naming the file, field, joint or the nodes that did
  // not come up.
  CanRobot(const Model& model, sim::SimulatedRobot& plant, double control_period_s, const MotorBackendOptions& options,
           const hw::JointCommand& hold);
  ~CanRobot() override;
  CanRobot(const CanRobot&) = delete;
  CanRobot& operator=(const CanRobot&) = delete;

  int numJoints() const override { return model_.nq(); }
  // The encoder state of the last cycle (does not wait) and the plant's sensors.
  void read(hw::JointState& joints, hw::SensorReadings& sensors) override;
  // One control period: the command out (RPDO1s + SYNC), the emulator's period of physics, the
  // TPDO1s in; faults of the schedule injected / cleared; the safe stop supervised (lastChange()).
  void write(const hw::JointCommand& command) override;
  // The drives' own kp when they keep the configuration's gains (command_gains: false), else empty.
  Eigen::VectorXd ownServoStiffness() const override;

  hw::SafeStopChange lastChange() const override { return last_change_; }
  bool safeStopped() const override;
  bool safeStopFollowing() const override;
  void holdSafeStop(hw::SafeStopHold at) override;
  const std::string& alarmText() const override;
  std::string alarmJoint() const override;

  const TrackingStats& tracking() const { return tracking_; }
  const can::CanConfig& config() const { return config_; }
  can::CanMotors& motors() { return *motors_; }
  can::NodeEmulator& emulator() { return *emulator_; }
  // Control periods in which the emulator's physics did not complete within 2 s (a stuck thread).
  long long plantTimeouts() const { return plant_timeouts_; }

 private:
  void start(const hw::JointCommand& hold);
  void applyFaultSchedule(double t_s);
  void waitForPlant(std::uint64_t cycles_before);
  hw::SafeStopChange supervise();

  const Model& model_;
  sim::SimulatedRobot& plant_robot_;
  MotorBackendOptions options_;
  can::CanConfig config_;
  std::vector<std::string> addresses_;
  std::vector<std::unique_ptr<can::BusHub>> hubs_;
  std::unique_ptr<can::BulletJointPlant> plant_;
  std::unique_ptr<can::NodeEmulator> emulator_;
  std::unique_ptr<can::CanMotors> motors_;
  std::vector<std::jthread> threads_;
  hw::JointState state_;
  Eigen::VectorXd q_target_prev_, err_rad_;  // sized once: write() does not allocate
  bool have_prev_ = false;
  TrackingStats tracking_;
  std::vector<int> fault_q_;
  std::vector<std::uint8_t> fault_state_;  // 0 pending, 1 injected, 2 cleared
  double last_ack_s_ = -1e9;
  double walk_t0_s_ = -1.0;  // simulated time of the first cycle whose set-points moved
  double last_moving_s_ = -1e9;  // simulated time of the last cycle whose set-points moved (log gate)
  long long plant_timeouts_ = 0;
  hw::SafeStopChange last_change_ = hw::SafeStopChange::none;
};

// The robot the session drives for `options`: null for sim (the simulated robot `plant` is the
// robot), a CanRobot over `plant` for can (brought up holding `hold`). Throws as CanRobot.
std::unique_ptr<hw::RobotInterface> motorBackendRobot(const MotorBackendOptions& options, const Model& model,
                                                      sim::SimulatedRobot& plant, double control_period_s,
                                                      const hw::JointCommand& hold);

}  // namespace walk::server
