#pragma once
// The CANopen master of one bus (the server side; the dissertation's C32 adaptor + PC).
//
// Per control cycle: sendCycle() queues one RPDO1 per node (controlword, target position, torque
// offset) and then the SYNC, plus pending expedited SDOs (one in flight per node), and flushes the
// priority send queue (send_queue.hpp); receive() takes what came back: TPDO1 (position, velocity,
// torque), TPDO2 (statusword), heartbeats, EMCY and SDO responses; supervise() runs the heartbeat
// consumer (alarm when a node is silent for longer than the consumer time) and SDO timeouts.
//
// Bring-up of every node (phases): NMT reset communication -> boot-up -> configuration by SDO
// (heartbeat producer time, mode of operation, PID gains, software limits, following-error window;
// IP: buffer clear and interpolation period) -> NMT start -> CiA 402 enabling sequence
// (shutdown, switch on, enable operation, driven by the statusword) with the target held at the
// actual position -> Ready (the heartbeat consumer starts here). A node that boots again (it was lost and returned) is configured again.
//
// Lockstep: receive() waits until every live node has answered the last SYNC with its TPDO1 and no
// SDO to a live node is in flight, so each cycle sees the same data whatever the machine's load:
// up to lockstep_timeout_s (wall time) for the first answer on the bus (a loaded machine may
// deschedule the emulator), then lockstep_rest_timeout_s for the rest; a node still missing then is
// marked stale (not waited for until it sends a TPDO1 again: a silent or lost node). Nothing
// allocates per cycle except alarm messages.
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "walk/can/can_config.hpp"
#include "walk/can/canopen.hpp"
#include "walk/can/candump_log.hpp"
#include "walk/can/send_queue.hpp"
#include "walk/can/transport.hpp"

namespace walk::can {

enum class NodePhase { Unknown, WaitBoot, Configuring, Starting, Enabling, Ready, Lost };
const char* nodePhaseName(NodePhase p);

struct MasterOptions {
  bool lockstep = true;
  double lockstep_timeout_s = 2.0;       // wall time a lockstep cycle waits for the first answer of the bus
  double lockstep_rest_timeout_s = 0.2;  // then for the other nodes (a node missing after that is stale)
  double sdo_timeout_s = 0.1;        // master time
  double boot_retry_s = 0.5;         // resend NMT reset communication when a node stays silent
};

struct SdoRequest {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::uint32_t value = 0;
  std::int8_t size = 0;  // 1..4 write, 0 read
};

struct MasterNode {
  JointCanConfig cfg;
  double counts_per_rad = 1.0, rated_torque_Nm = 1.0;
  NodePhase phase = NodePhase::Unknown;
  // Feedback.
  std::int32_t position_counts = 0;
  double q_rad = 0.0, q_dot_rad_s = 0.0, tau_Nm = 0.0;
  bool have_position = false, fresh = false, stale = false;
  std::uint16_t statusword = 0, error_code = 0;
  bool have_status = false;
  canopen::DriveState drive = canopen::DriveState::NotReadyToSwitchOn;
  // Heartbeat consumer and EMCY.
  bool hb_monitoring = false, hb_lost = false;
  double last_heartbeat_s = 0.0, hb_lost_at_s = 0.0;
  std::uint8_t nmt_reported = 0xFF;
  std::uint16_t emcy_code = 0;
  bool emcy_active = false;
  double emcy_at_s = 0.0;
  // Command.
  std::int32_t target_counts = 0;
  std::int16_t tau_ff_permille = 0;
  std::int16_t v_ff_mrad_s = 0;          // velocity offset (0x60B1) [1e-3 rad/s]
  bool fault_reset_requested = false;
  std::uint16_t last_controlword = 0;
  bool controlword_sent = false;         // last_controlword reached the node (RPDO2 is event-driven)
  // SDO client: a ring of requests, one in flight.
  std::array<SdoRequest, 32> sdo_ring{};
  int sdo_head = 0, sdo_count = 0;
  bool sdo_in_flight = false;
  double sdo_sent_s = 0.0;
  std::uint64_t sdo_done = 0, sdo_aborts = 0, sdo_timeouts = 0;
  std::uint32_t last_abort_code = 0;
  std::uint32_t last_read_value = 0;
  double last_boot_request_s = -1e9;
  bool alarm() const { return hb_lost || emcy_active || drive == canopen::DriveState::Fault; }
};

struct MasterStats {
  std::uint64_t cycles = 0, tx_frames = 0, rx_frames = 0, tpdo1 = 0, heartbeats = 0, emcy = 0, boots = 0;
  std::uint64_t lockstep_timeouts = 0, send_queue_full = 0;
};

class CanopenMaster {
 public:
  CanopenMaster(const BusConfig& bus, const CanConfig& config, std::unique_ptr<CanTransport> transport, MasterOptions options = {},
                CandumpWriter* log = nullptr);

  const std::string& name() const { return bus_.name; }
  int numNodes() const { return static_cast<int>(nodes_.size()); }
  MasterNode& node(int k) { return nodes_[static_cast<std::size_t>(k)]; }
  const MasterNode& node(int k) const { return nodes_[static_cast<std::size_t>(k)]; }
  CanTransport& transport() { return *transport_; }
  const MasterStats& stats() const { return stats_; }
  SendQueue& sendQueue() { return queue_; }

  // The command of node k for the next SYNC (ignored until the node is Ready): position, torque
  // offset (0x60B2) and velocity offset (0x60B1).
  void setTarget(int k, double q_rad, double tau_ff_Nm, double q_dot_ff_rad_s = 0.0);
  void setHalt(bool halt) { halt_ = halt; }
  // IP mode: one RPDO (a set-point into the node's 0x60C4 FIFO) per ready node, no SYNC.
  void sendSetpoints(double now_s);
  void sendCycle(double now_s);
  // Returns the wall time spent blocked in poll() waiting for the nodes (lockstep).
  double receive(double now_s);
  // receive() of several buses at once: every bus is drained, then one poll() waits on all the
  // buses still waiting for their nodes (one entry per connection: the buses of a hub link share
  // one, and one read serves them all), each bus with its own lockstep deadlines. Returns the wall
  // time spent blocked in poll().
  static double receiveAll(CanopenMaster* const* masters, int n, double now_s);
  void supervise(double now_s);

  // Expedited SDO (queued, Bulk priority). False when the node's request ring is full.
  bool queueSdoWrite(int k, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int size);
  bool queueSdoRead(int k, std::uint16_t index, std::uint8_t sub);
  void requestFaultReset(int k) { nodes_[static_cast<std::size_t>(k)].fault_reset_requested = true; }

  bool allReady() const;
  bool anyAlarm() const;
  // The first alarm as text (bus, node, joint, what, when); empty when none.
  std::string alarmText() const;

 private:
  void queueFrame(const CanFrame& f);
  void flush();
  void handle(const CanFrame& f, double now_s);
  void configure(MasterNode& n, double now_s);
  void sendSdo(MasterNode& n, double now_s);
  std::uint16_t controlwordFor(MasterNode& n);
  void rpdo(MasterNode& n);
  bool waitingForNodes() const;
  int drain(double now_s);
  void markStale();
  void continueSdo(double now_s);

  BusConfig bus_;
  CanConfig config_;
  std::unique_ptr<CanTransport> transport_;
  MasterOptions options_;
  CandumpWriter* log_;
  std::vector<MasterNode> nodes_;
  std::array<int, 128> by_node_{};
  SendQueue queue_;
  bool halt_ = false;
  bool reset_sent_ = false;
  int tpdo_this_cycle_ = 0;
  static constexpr int kRxBatch = 64;
  CanFrame rx_[kRxBatch];
  double rx_t_[kRxBatch];
  MasterStats stats_;
};

}  // namespace walk::can
