#pragma once
// One emulated motor node: the C30 local controller of Fig. 7-4 behind a CANopen (CiA 301) and
// drive-profile (CiA 402) interface.
//
// State machine after Fig. 7-4: one primary and one secondary state at a time.
//   primary (time consuming, every 5 kHz tick):  Idle | PidControl | MechanismInit (homing)
//   secondary (light, run as soon as requested): Idle | SetEncoder | InitParameters | SetParameter | ReadSensors
// The CiA 402 power state machine (switch on disabled -> ready -> switched on -> operation enabled,
// fault) selects the primary state: PidControl when operation is enabled in CSP or IP mode,
// MechanismInit when homing has been started, Idle (motor voltage 0) otherwise.
//
// PID at pid_rate_hz (5 kHz) on the quantised encoder, output as a joint torque
//     tau* = kp e + ki int(e) + kd (q_dot_ref - q_dot) + tau_ff,  e = q_ref - q   (clipped to the max torque)
// turned into the H-bridge voltage by the motor's constants (DcMotorGearbox::voltageFor). The
// reference moves from the previous set-point to the one latched at a SYNC over one control period
// (CSP: the RPDO1's target; IP: the next entry of the 0x60C4 FIFO of 4 set-points):
//   linear (csp_interpolation: linear): a ramp, q_dot_ref its slope (the velocity offset unused);
//   cubic  (csp_interpolation: cubic): the Hermite cubic through (previous set-point, previous
//          velocity offset 0x60B1) and (new set-point, new velocity offset), q_dot_ref its
//          derivative, and its acceleration times the drive's inertia (N^2 J_rotor + load inertia)
//          added as torque feed-forward: the position / velocity / acceleration feed-forward of a
//          servo drive's cascade fed by CSP with velocity offset.
// The torque offset 0x60B2 is added to the PID's torque. The controlword comes in RPDO2
// (event-driven) and acts at once; RPDO1's target, offsets are latched at the next SYNC.
//
// Faults: over-current (|i| > limit for over_current_time_s), following error (|e| > window for
// the timeout) -> CiA 402 Fault, EMCY sent at once; injected faults: OverCurrent (the current
// sensor reads twice the limit), FollowingError (the encoder slips by twice the window),
// LostNode (power off: silent; on return a power-on reset with a boot-up message; the position is
// kept, as with an absolute encoder), Silence (the node runs on but its transmitter is dead).
//
// Lockstep: on a SYNC the node first advances its time by one control period, then samples and
// sends its TPDOs, so the master's reading after a SYNC is the state one period later.
// With an external plant (setExternalPlant, hardware in the loop) a SYNC only latches the set-point
// and marks the node syncPending(); the emulator then runs the ticks of all nodes interleaved with
// the plant's physics steps (tickExternal) and has each node send its feedback (sendFeedback).
#include <array>
#include <cstdint>
#include <vector>

#include "walk/can/can_config.hpp"
#include "walk/can/canopen.hpp"
#include "walk/can/dc_motor.hpp"
#include "walk/can/frame.hpp"
#include "walk/can/joint_plant.hpp"

namespace walk::can {

enum class PrimaryState { Idle = 0, PidControl, MechanismInit };
enum class SecondaryState { Idle = 0, SetEncoder, InitParameters, SetParameter, ReadSensors };
enum class NodeFault { None, OverCurrent, FollowingError, LostNode, Silence };
const char* primaryStateName(PrimaryState s);
const char* secondaryStateName(SecondaryState s);

struct NodeCounters {
  std::array<std::uint64_t, 3> primary_ticks{};     // PID ticks spent in each primary state
  std::array<std::uint64_t, 5> secondary_runs{};    // times each secondary state ran
  std::uint64_t syncs = 0, rpdos = 0, sdo_requests = 0, emcy_sent = 0, heartbeats = 0;
  std::uint64_t ip_overflows = 0, ip_underflows = 0;
};

class MotorNode {
 public:
  MotorNode(const JointCanConfig& joint, const CanConfig& robot, bool lockstep, double pid_rate_hz = 5000.0, int substeps = 4);

  int nodeId() const { return cfg_.node; }
  const JointCanConfig& config() const { return cfg_; }
  // Power-on: boot-up message, pre-operational, parameters initialised.
  void powerOn(std::vector<CanFrame>& out);
  // One received frame (NMT, SYNC, RPDO1 of this node, SDO request to this node).
  void handle(const CanFrame& f, std::vector<CanFrame>& out);
  // Free-running time: PID ticks for dt_s (lockstep nodes advance on SYNC instead).
  void advance(double dt_s, std::vector<CanFrame>& out);

  void setLoadTorque(double tau_Nm) { tau_load_ = tau_Nm; }
  // Drives `plant` instead of the node's own motor model (nullptr: back to the own model). The
  // plant must outlive the node; the encoder then reads plant->position().
  void setExternalPlant(JointPlant* plant);
  bool syncPending() const { return sync_pending_; }
  // External plant: one PID tick (5 kHz) / the TPDO1 after the control period's ticks.
  void tickExternal(std::vector<CanFrame>& out) { tick(out); }
  void sendFeedback(std::vector<CanFrame>& out);
  // Puts the mechanism at q_rad at rest; the encoder reads q_rad + encoder_error_rad.
  void setMechanismPosition(double q_rad, double encoder_error_rad = 0.0);
  void injectFault(NodeFault f, std::vector<CanFrame>& out);
  void clearFault(std::vector<CanFrame>& out);
  NodeFault injectedFault() const { return fault_; }

  double time_s() const { return t_s_; }
  double truePosition() const { return motor_.q(); }
  double measuredPosition() const;
  double reference() const { return q_ref_; }
  std::int32_t encoderCounts() const;
  const DcMotorGearbox& motor() const { return motor_; }   // the own motor model
  double velocity() const { return external_ ? external_->velocity() : motor_.qDot(); }
  double current() const { return external_ ? external_->current() : motor_.current(); }
  double motorTorque() const { return external_ ? external_->jointTorque() : motor_.jointTorque(); }
  PrimaryState primary() const { return primary_; }
  SecondaryState lastSecondary() const { return last_secondary_; }
  canopen::DriveState driveState() const { return drive_; }
  canopen::NmtState nmtState() const { return nmt_; }
  std::uint16_t statusword() const;
  std::uint16_t statuswordFlags() const;  // statusword() without target reached (no encoder read)
  std::uint16_t errorCode() const { return error_code_; }
  int ipBufferLevel() const { return ip_count_; }
  bool homed() const { return homed_; }
  const NodeCounters& counters() const { return counters_; }

 private:
  void runSecondary(SecondaryState s);
  void initParameters();
  void tick(std::vector<CanFrame>& out);
  void pid(double dt, std::vector<CanFrame>& out);
  void homing(double dt, std::vector<CanFrame>& out);
  void onSync(std::vector<CanFrame>& out);
  void onRpdo(const CanFrame& f, std::vector<CanFrame>& out);
  void onControlword(const CanFrame& f, std::vector<CanFrame>& out);
  void hold();
  void onSdo(const CanFrame& f, std::vector<CanFrame>& out);
  void onNmt(canopen::NmtCommand cmd, std::vector<CanFrame>& out);
  void controlword(std::uint16_t cw, std::vector<CanFrame>& out);
  void enterFault(std::uint16_t code, std::vector<CanFrame>& out);
  void emit(const CanFrame& f, std::vector<CanFrame>& out);
  void sendStatusIfChanged(std::vector<CanFrame>& out, bool force);
  void heartbeatIfDue(std::vector<CanFrame>& out);
  bool sdoWrite(std::uint16_t index, std::uint8_t sub, std::uint32_t value, std::uint32_t& abort_code);
  bool sdoRead(std::uint16_t index, std::uint8_t sub, std::uint32_t& value, int& size, std::uint32_t& abort_code);
  void latchSetpoint(std::int32_t target_counts);
  void updatePrimary();
  double plantQ() const { return external_ ? external_->position() : motor_.q(); }
  void restartFromMeasured();
  void drivePlant(double voltage_V, double dt_s);
  bool transmitting() const { return fault_ != NodeFault::LostNode && fault_ != NodeFault::Silence; }

  JointCanConfig cfg_;
  const bool lockstep_;
  const double period_s_;
  const double pid_dt_;
  const int substeps_;
  const double counts_per_rad_;
  const double rated_torque_;
  bool cubic_;                  // 0x60C0 interpolation sub mode: -2 cubic, 0 linear
  const double drive_inertia_;  // acceleration feed-forward [kg m^2] (cubic only)
  DcMotorGearbox motor_;
  JointPlant* external_ = nullptr;
  bool sync_pending_ = false;

  // Object dictionary (the configurable part).
  PidGains gains_;
  std::uint16_t heartbeat_ms_ = 0;
  canopen::Mode mode_ = canopen::Mode::CyclicSyncPosition;
  std::uint32_t following_window_counts_ = 0;
  std::uint16_t following_timeout_ms_ = 20;
  std::uint16_t max_torque_permille_ = 1000;
  std::int32_t limit_min_counts_ = INT32_MIN, limit_max_counts_ = INT32_MAX;
  std::int32_t home_offset_counts_ = 0;
  std::int8_t homing_method_ = 35;
  std::uint32_t homing_speed_counts_s_ = 0;
  int ip_buffer_size_ = 4;
  double status_inhibit_s_ = 0.1;

  // State.
  canopen::NmtState nmt_ = canopen::NmtState::BootUp;
  canopen::DriveState drive_ = canopen::DriveState::SwitchOnDisabled;
  PrimaryState primary_ = PrimaryState::Idle;
  SecondaryState last_secondary_ = SecondaryState::Idle;
  NodeFault fault_ = NodeFault::None;
  std::uint16_t last_cw_ = 0;
  std::uint16_t error_code_ = 0;
  bool halt_ = false, homing_active_ = false, homed_ = false, homing_attained_ = false, following_error_bit_ = false;
  double t_s_ = 0.0, next_heartbeat_s_ = 0.0, last_status_s_ = -1e9;
  std::uint16_t last_status_sent_ = 0xFFFF, last_error_sent_ = 0xFFFF;
  double encoder_offset_rad_ = 0.0;   // encoder reading = true angle + offset (quantised)
  double tau_load_ = 0.0, tau_ff_ = 0.0, tau_ff_pending_ = 0.0;
  double q_ref_ = 0.0, q_from_ = 0.0, q_to_ = 0.0, segment_t_ = 0.0;
  double v_ref_ = 0.0, v_from_ = 0.0, v_to_ = 0.0, v_ff_pending_ = 0.0;
  std::int32_t pending_target_ = 0;
  bool have_pending_target_ = false;
  std::array<std::int32_t, 16> ip_fifo_{};
  int ip_head_ = 0, ip_count_ = 0;
  double integral_ = 0.0, q_meas_prev_ = 0.0, q_dot_filtered_ = 0.0;
  double over_current_s_ = 0.0, following_s_ = 0.0;
  double q_dot_sample_ = 0.0, tau_sample_ = 0.0;
  NodeCounters counters_;
};

}  // namespace walk::can
