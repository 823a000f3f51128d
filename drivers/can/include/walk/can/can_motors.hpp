#pragma once
// The server's `can` motor backend: hw::MotorInterface over one CanopenMaster per bus of the
// robot's CAN configuration (same interface as walk::sim::SimulatedMotors).
//
//   write(): joint targets, velocity set-points (velocity offset 0x60B1) and feed-forward torques
//            (torque offset 0x60B2) go into each bus's RPDO1s, then the SYNC; with the
//            configuration's command_gains, changed gains (kp, kd) go to the nodes by expedited
//            SDO (0x2100), at bulk priority (otherwise the drives keep the configuration's gains).
//   read():  encoder positions, velocities and torques from the TPDOs of the last SYNC;
//            fault bits: kFaultCommunication (node lost, silent or not ready), kFaultDrive (EMCY /
//            drive fault).
// Safe stop: any alarm (a node silent for longer than the heartbeat consumer time, an EMCY, a drive
// fault) latches a safe stop: every node holds the position read when the alarm came (halt bit
// set), the caller's commands are ignored, safeStopped() is true and alarmText() says why. When the
// node returns (boot-up: configured and enabled again; EMCY cleared) the alarm clears; a lost node
// is brought up again by itself, a faulted drive needs acknowledgeFaults() (fault reset).
// acknowledgeFaults() releases the safe stop once no alarm is left and every node is ready.
// Following safe stop (CanMotorsOptions::safe_stop_follows_commands, the server's walking robot):
// the alarm latches the safe stop but the caller's commands keep going to every node (halt bit
// clear), so that the controller can finish the step in progress into double support; the caller
// then calls holdSafeStop(), which holds either the measured positions (as above) or its last
// command (targets and feed-forward torques: the controller's final standing command). The safe
// stop is not released while it follows.
//
// Time: lockstep, t_s = cycles x control period (the emulator advances on each SYNC); otherwise
// the steady clock.
#include <memory>
#include <string>
#include <vector>

#include "walk/can/bus_load.hpp"
#include "walk/can/can_config.hpp"
#include "walk/can/candump_log.hpp"
#include "walk/can/canopen_master.hpp"
#include "walk/hw/motor_interface.hpp"
#include "walk/hw/robot_interface.hpp"

namespace walk::can {

struct CanMotorsOptions {
  MasterOptions master;
  std::string log_path;                     // candump log of all buses ("" = none); limits: CanConfig::log
  std::vector<std::string> hub_addresses;   // per bus, for the user-space transport (default "@walk-can-<bus>")
  // One connection for all buses without SocketCAN: the hub's link address (hub_link.hpp; its bus
  // order is the configuration's). "" = a connection per bus (hub_addresses).
  std::string hub_link_address;
  // An alarm latches a following safe stop (see above) instead of holding at once.
  bool safe_stop_follows_commands = false;
};

// What holdSafeStop() holds (hw::SafeStopHold, robot_interface.hpp).
using hw::SafeStopHold;

class CanMotors final : public hw::MotorInterface {
 public:
  // `config` must be resolved against the model (resolveJoints) and cover joints 0..n_joints-1;
  // checks the bus load (throws std::invalid_argument with the numbers above the limit); opens
  // each bus with openTransport (SocketCAN if its interface exists, else the hub).
  CanMotors(const CanConfig& config, int n_joints, CanMotorsOptions options = {});
  // With transports given (one per bus, in the configuration's order).
  CanMotors(const CanConfig& config, int n_joints, std::vector<std::unique_ptr<CanTransport>> transports, CanMotorsOptions options = {});

  int numJoints() const override { return n_; }
  void read(hw::JointState& state) override;
  void write(const hw::JointCommand& command) override;
  // Without the configuration's command_gains: each drive's kp (the gains it keeps), else empty.
  Eigen::VectorXd ownServoStiffness() const override;

  // Runs hold cycles (write + read) until every node is ready; false after max_cycles cycles
  // once at least min_wall_s of wall time has passed (the master does not wait for boot-up
  // messages, so on a loaded machine a descheduled emulator could otherwise miss the cycle budget).
  bool start(int max_cycles = 1000, double min_wall_s = 2.0);
  // IP mode: one more set-point into every node's FIFO, without a SYNC.
  void pushSetpoint(const hw::JointCommand& command);

  bool safeStopped() const { return safe_stop_; }
  // A following safe stop not yet held: the caller's commands still go out.
  bool safeStopFollowing() const { return safe_stop_ && following_; }
  // Ends the following of a safe stop: from the next write() every node holds `at`.
  void holdSafeStop(SafeStopHold at);
  const std::string& alarmText() const { return alarm_text_; }
  double alarmTime_s() const { return alarm_t_s_; }
  bool anyAlarm() const;
  bool allReady() const;
  // Fault reset to every faulted drive; releases the safe stop when nothing is left to report.
  bool acknowledgeFaults();

  double time_s() const;
  // Wall time read() has spent blocked waiting for the nodes' answers so far (lockstep): the rest
  // of write() + read() is the master's own work, transport system calls included.
  double lockstepWait_s() const { return wait_s_; }
  const std::vector<BusLoad>& busLoads() const { return loads_; }
  // The candump log (options.log_path; limits from the configuration's `log:`), or null.
  CandumpWriter* log() { return log_.get(); }
  int numBuses() const { return static_cast<int>(masters_.size()); }
  CanopenMaster& master(int bus) { return *masters_[static_cast<std::size_t>(bus)]; }
  const std::vector<std::string>& transportReasons() const { return reasons_; }

 private:
  struct JointRef {
    int bus = -1, k = -1;
  };
  void init(std::vector<std::unique_ptr<CanTransport>> transports);
  void checkCommand(const hw::JointCommand& c) const;
  void setTargets(const hw::JointCommand& c);
  void updateSafeStop();
  void flushSends();

  CanConfig config_;
  int n_;
  CanMotorsOptions options_;
  std::vector<BusLoad> loads_;
  std::unique_ptr<CandumpWriter> log_;
  std::vector<std::unique_ptr<CanopenMaster>> masters_;
  std::vector<std::string> reasons_;
  std::vector<JointRef> joints_;
  std::vector<std::string> joint_names_;
  Eigen::VectorXd q_last_, q_hold_, tau_hold_, q_cmd_, tau_cmd_, kp_sent_, kd_sent_;
  bool safe_stop_ = false, following_ = false;
  std::string alarm_text_;
  double alarm_t_s_ = 0.0;
  long long cycles_ = 0;
  double t0_wall_s_ = 0.0;
  double wait_s_ = 0.0;
};

}  // namespace walk::can
