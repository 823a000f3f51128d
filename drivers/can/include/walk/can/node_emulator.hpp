#pragma once
// The motor-node emulator: one process (or thread) acting as every CAN node of a robot. Each bus
// of the configuration gets a transport (usually a UserSpaceTransport to that bus's hub); every
// joint on it is a MotorNode (Fig. 7-4 state machine, PID at 5 kHz on a DC motor + gearbox).
//
// Lockstep (default): nodes advance their time only on a SYNC of their bus (one control period
// each), so a test is deterministic whatever the machine's load. Free running: nodes advance by the
// wall clock between polls.
//
// Hardware in the loop (attachPlant): the nodes drive an external plant (a physics world) instead
// of their own motor models. Lockstep only: when every bus has had its SYNC, the emulator runs the
// control period as round(period / plant step) plant steps, each after round(pid_rate_hz x step)
// PID ticks of every node (5 kHz ticks, 1 kHz physics: 5 ticks per step), then every node sends its
// TPDO1. So all joints of the robot move together, whatever order the buses' SYNCs arrive in.
//
// The control calls (load torques, faults, inspection) are thread-safe: a test runs run() in a
// thread and drives the emulator from another.
#include <memory>
#include <mutex>
#include <poll.h>
#include <stop_token>
#include <vector>

#include "walk/can/can_config.hpp"
#include "walk/can/joint_plant.hpp"
#include "walk/can/motor_node.hpp"
#include "walk/can/transport.hpp"

namespace walk::can {

struct EmulatorOptions {
  bool lockstep = true;
  double pid_rate_hz = 5000.0;
  int physics_substeps = 4;
};

struct NodeSnapshot {
  int bus = -1, node = 0, q_index = -1;
  double t_s = 0.0, q_true_rad = 0.0, q_measured_rad = 0.0, q_ref_rad = 0.0, q_dot_rad_s = 0.0, current_A = 0.0, tau_Nm = 0.0;
  PrimaryState primary = PrimaryState::Idle;
  SecondaryState last_secondary = SecondaryState::Idle;
  canopen::DriveState drive = canopen::DriveState::SwitchOnDisabled;
  canopen::NmtState nmt = canopen::NmtState::BootUp;
  std::uint16_t statusword = 0, error_code = 0;
  int ip_buffer_level = 0;
  bool homed = false;
  NodeFault fault = NodeFault::None;
  NodeCounters counters;
};

class NodeEmulator {
 public:
  NodeEmulator(const CanConfig& config, EmulatorOptions options = {});

  // The transport of bus `bus` (index in config.buses). Call for every bus before run()/pollOnce().
  void attach(int bus, std::unique_ptr<CanTransport> transport);
  // Every node drives plant->joint(q_index) from now on (plant outlives the emulator's use of it).
  // Throws std::invalid_argument when not lockstep, std::out_of_range for a joint the plant lacks,
  // and for a plant step that is not a whole number of PID ticks or control periods of steps.
  void attachPlant(ExternalPlant& plant);
  // Control periods run against the external plant so far.
  std::uint64_t plantCycles() const;
  // Every node sends its boot-up message.
  void powerOn();
  // Handles what arrived (waiting up to timeout_s) and, free running, advances time. Returns frames handled.
  int pollOnce(double timeout_s);
  void run(std::stop_token stop);

  // Joint-indexed controls (q_index of the configuration); throw std::out_of_range for an unknown joint.
  void setLoadTorque(int q_index, double tau_Nm);
  void setMechanismPosition(int q_index, double q_rad, double encoder_error_rad = 0.0);
  void injectFault(int q_index, NodeFault fault);
  void clearFault(int q_index);
  NodeSnapshot snapshot(int q_index) const;
  int numNodes() const { return static_cast<int>(nodes_.size()); }
  std::vector<int> jointIndices() const;

 private:
  struct Entry {
    int bus;
    MotorNode node;
  };
  Entry& entry(int q_index);
  const Entry& entry(int q_index) const;
  void flush(int bus);       // the bus's outbox to its transport
  void sendStaged();         // what the transports hold back (a hub link: all buses in one packet)
  void runPlantCycleIfSynced();

  CanConfig config_;
  EmulatorOptions options_;
  std::vector<Entry> nodes_;
  std::vector<std::vector<int>> bus_nodes_;   // per bus: indices into nodes_
  std::vector<int> by_joint_;                 // q_index -> index into nodes_
  std::vector<std::unique_ptr<CanTransport>> transports_;
  std::vector<std::vector<CanFrame>> outbox_;
  std::vector<pollfd> fds_;
  mutable std::mutex mutex_;
  double last_wall_s_ = -1.0;
  ExternalPlant* plant_ = nullptr;
  int plant_steps_per_period_ = 0, ticks_per_plant_step_ = 0;
  std::uint64_t plant_cycles_ = 0;
};

}  // namespace walk::can
