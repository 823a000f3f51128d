// The emulated motor node: Fig. 7-4 state machine, CiA 402 drive, PID on the DC motor (motor_node.hpp).
#include "walk/can/motor_node.hpp"

#include <algorithm>
#include <climits>
#include <cmath>

#include "walk/can/sdo.hpp"

namespace walk::can {

using namespace canopen;

const char* primaryStateName(PrimaryState s) {
  switch (s) {
    case PrimaryState::Idle: return "idle";
    case PrimaryState::PidControl: return "PID control";
    case PrimaryState::MechanismInit: return "mechanism initialisation";
  }
  return "?";
}

const char* secondaryStateName(SecondaryState s) {
  switch (s) {
    case SecondaryState::Idle: return "idle";
    case SecondaryState::SetEncoder: return "set encoder";
    case SecondaryState::InitParameters: return "initialise parameters";
    case SecondaryState::SetParameter: return "set parameter";
    case SecondaryState::ReadSensors: return "read sensors";
  }
  return "?";
}

MotorNode::MotorNode(const JointCanConfig& joint, const CanConfig& robot, bool lockstep, double pid_rate_hz, int substeps)
    : cfg_(joint),
      lockstep_(lockstep),
      period_s_(robot.control_period_s),
      pid_dt_(1.0 / pid_rate_hz),
      substeps_(std::max(1, substeps)),
      counts_per_rad_(joint.motor.countsPerRad()),
      rated_torque_(joint.motor.ratedTorqueNm()),
      cubic_(robot.interpolation == CspInterpolation::Cubic),
      drive_inertia_(joint.motor.driveInertiaKgm2()),
      motor_(joint.motor) {
  ip_buffer_size_ = std::clamp(robot.ip_buffer_size, 1, static_cast<int>(ip_fifo_.size()));
  status_inhibit_s_ = robot.status_event_rate_hz > 0 ? 1.0 / robot.status_event_rate_hz : 0.0;
  initParameters();
  setMechanismPosition(0.0);
}

double MotorNode::measuredPosition() const { return encoderCounts() / counts_per_rad_; }

std::int32_t MotorNode::encoderCounts() const {
  return static_cast<std::int32_t>(std::floor((plantQ() + encoder_offset_rad_) * counts_per_rad_));
}

void MotorNode::setExternalPlant(JointPlant* plant) {
  external_ = plant;
  sync_pending_ = false;
  restartFromMeasured();
  q_dot_filtered_ = 0.0;
  integral_ = 0.0;
}

// The set-point interpolation restarts from where the joint is (no jump when the drive is enabled,
// homed, powered on or given another mechanism): reference, cubic segment ends and the previous
// measurement all at the measured position, at rest.
void MotorNode::restartFromMeasured() {
  q_ref_ = q_from_ = q_to_ = measuredPosition();
  v_from_ = v_to_ = 0.0;
  q_meas_prev_ = q_ref_;
}

void MotorNode::drivePlant(double voltage_V, double dt_s) {
  if (external_) {
    external_->drive(voltage_V, dt_s);
    return;
  }
  for (int k = 0; k < substeps_; ++k) motor_.step(voltage_V, tau_load_, dt_s / substeps_);
}

void MotorNode::setMechanismPosition(double q_rad, double encoder_error_rad) {
  if (!external_) motor_.reset(q_rad);  // an external mechanism is placed by its owner
  encoder_offset_rad_ = encoder_error_rad;
  restartFromMeasured();
  q_dot_filtered_ = 0.0;
  integral_ = 0.0;
}

void MotorNode::initParameters() {
  gains_ = cfg_.gains;
  heartbeat_ms_ = 0;
  mode_ = Mode::CyclicSyncPosition;
  following_window_counts_ = static_cast<std::uint32_t>(cfg_.following_error_rad * counts_per_rad_);
  following_timeout_ms_ = static_cast<std::uint16_t>(std::lround(cfg_.following_error_time_s * 1e3));
  max_torque_permille_ = 1000;
  limit_min_counts_ = static_cast<std::int32_t>(std::lround(cfg_.q_min_rad * counts_per_rad_));
  limit_max_counts_ = static_cast<std::int32_t>(std::lround(cfg_.q_max_rad * counts_per_rad_));
  home_offset_counts_ = 0;
  homing_method_ = 35;
  homing_speed_counts_s_ = static_cast<std::uint32_t>(0.2 * counts_per_rad_);
  ip_head_ = ip_count_ = 0;
}

void MotorNode::runSecondary(SecondaryState s) {
  last_secondary_ = s;
  ++counters_.secondary_runs[static_cast<std::size_t>(s)];
  if (s == SecondaryState::InitParameters) initParameters();
}

void MotorNode::emit(const CanFrame& f, std::vector<CanFrame>& out) {
  if (transmitting()) out.push_back(f);
}

std::uint16_t MotorNode::statusword() const {
  std::uint16_t sw = statuswordFlags();
  if (drive_ == DriveState::OperationEnabled && std::abs(q_to_ - measuredPosition()) * counts_per_rad_ < 64) sw |= kSwTargetReached;
  return sw;
}

std::uint16_t MotorNode::statuswordFlags() const {
  std::uint16_t sw = 0;
  switch (drive_) {
    case DriveState::SwitchOnDisabled: sw = 0x0040; break;
    case DriveState::ReadyToSwitchOn: sw = 0x0031; break;
    case DriveState::SwitchedOn: sw = 0x0033; break;
    case DriveState::OperationEnabled: sw = 0x0037; break;
    case DriveState::Fault: sw = 0x0008; break;
    default: sw = 0x0000; break;
  }
  sw |= 0x0200;  // remote
  if (drive_ == DriveState::OperationEnabled) {
    const bool bit12 = (mode_ == Mode::CyclicSyncPosition && !halt_) || (mode_ == Mode::InterpolatedPosition && (last_cw_ & kCwOperationModeBit4)) ||
                       (mode_ == Mode::Homing && homing_attained_);
    if (bit12) sw |= kSwOperationModeBit12;
  }
  if (following_error_bit_) sw |= kSwOperationModeBit13;
  return sw;
}

void MotorNode::sendStatusIfChanged(std::vector<CanFrame>& out, bool force) {
  if (nmt_ != NmtState::Operational) return;
  // Target reached alone is no event (it flickers with the encoder): compare without it, and read
  // the encoder only for a frame that goes out.
  const std::uint16_t flags = statuswordFlags();
  const bool changed = flags != (last_status_sent_ & ~kSwTargetReached) || error_code_ != last_error_sent_;
  if (!changed && !force) return;
  if (!force && t_s_ - last_status_s_ < status_inhibit_s_ - 1e-9) return;  // inhibit time: sent later
  const std::uint16_t sw = statusword();
  std::uint8_t d[4];
  putU16(d, sw);
  putU16(d + 2, error_code_);
  emit(makeFrame(kTpdo2Base + static_cast<std::uint32_t>(cfg_.node), d, 4), out);
  last_status_sent_ = sw;
  last_error_sent_ = error_code_;
  last_status_s_ = t_s_;
}

void MotorNode::heartbeatIfDue(std::vector<CanFrame>& out) {
  if (heartbeat_ms_ == 0 || t_s_ + 1e-9 < next_heartbeat_s_) return;
  emit(makeFrame(kHeartbeatBase + static_cast<std::uint32_t>(cfg_.node), {static_cast<std::uint8_t>(nmt_)}), out);
  ++counters_.heartbeats;
  const double period = heartbeat_ms_ * 1e-3;
  next_heartbeat_s_ += period;
  if (next_heartbeat_s_ <= t_s_) next_heartbeat_s_ = t_s_ + period;
}

void MotorNode::powerOn(std::vector<CanFrame>& out) {
  fault_ = NodeFault::None;
  runSecondary(SecondaryState::InitParameters);
  drive_ = DriveState::SwitchOnDisabled;
  primary_ = PrimaryState::Idle;
  following_error_bit_ = false;
  error_code_ = 0;
  last_cw_ = 0;
  last_status_sent_ = last_error_sent_ = 0xFFFF;
  restartFromMeasured();
  nmt_ = NmtState::PreOperational;
  emit(makeFrame(kHeartbeatBase + static_cast<std::uint32_t>(cfg_.node), {static_cast<std::uint8_t>(NmtState::BootUp)}), out);
}

void MotorNode::enterFault(std::uint16_t code, std::vector<CanFrame>& out) {
  if (drive_ == DriveState::Fault) return;
  drive_ = DriveState::Fault;
  error_code_ = code;
  homing_active_ = false;
  updatePrimary();
  std::uint8_t reg = 0x01;  // generic error
  if (code == kEmcyOverCurrent) reg |= 0x02;
  if (code == kEmcyFollowingError) reg |= 0x20;  // device-profile specific
  std::uint8_t d[8] = {0, 0, reg, 0, 0, 0, 0, 0};
  putU16(d, code);
  emit(makeFrame(kEmcyBase + static_cast<std::uint32_t>(cfg_.node), d, 8), out);
  ++counters_.emcy_sent;
  sendStatusIfChanged(out, true);
}

void MotorNode::updatePrimary() {
  PrimaryState p = PrimaryState::Idle;
  if (drive_ == DriveState::OperationEnabled) p = (mode_ == Mode::Homing && homing_active_) ? PrimaryState::MechanismInit : PrimaryState::PidControl;
  if (p != PrimaryState::PidControl && primary_ == PrimaryState::PidControl) integral_ = 0.0;
  primary_ = p;
}

void MotorNode::controlword(std::uint16_t cw, std::vector<CanFrame>& out) {
  const bool reset_edge = (cw & kCwFaultReset) && !(last_cw_ & kCwFaultReset);
  const bool bit4_edge = (cw & kCwOperationModeBit4) && !(last_cw_ & kCwOperationModeBit4);
  const std::uint16_t c = cw & 0x8F;
  if (drive_ == DriveState::Fault) {
    if (reset_edge && fault_ != NodeFault::OverCurrent && fault_ != NodeFault::FollowingError) {
      drive_ = DriveState::SwitchOnDisabled;
      error_code_ = kEmcyNoError;
      following_error_bit_ = false;
      over_current_s_ = following_s_ = 0.0;
      std::uint8_t d[8] = {0, 0, 0, 0, 0, 0, 0, 0};
      emit(makeFrame(kEmcyBase + static_cast<std::uint32_t>(cfg_.node), d, 8), out);  // error reset
    }
  } else if (!(cw & 0x02) || !(cw & 0x04)) {
    drive_ = DriveState::SwitchOnDisabled;  // disable voltage / quick stop
  } else {
    auto enable = [&] {
      drive_ = DriveState::OperationEnabled;
      restartFromMeasured();
      integral_ = 0.0;
      have_pending_target_ = false;
      ip_head_ = ip_count_ = 0;
    };
    switch (drive_) {
      case DriveState::SwitchOnDisabled:
        if ((cw & 0x87) == 0x06) drive_ = DriveState::ReadyToSwitchOn;
        break;
      case DriveState::ReadyToSwitchOn:
        if (c == 0x07) drive_ = DriveState::SwitchedOn;
        else if (c == 0x0F) enable();
        break;
      case DriveState::SwitchedOn:
        if (c == 0x0F) enable();
        else if (c == 0x06) drive_ = DriveState::ReadyToSwitchOn;
        break;
      case DriveState::OperationEnabled:
        if (c == 0x07) drive_ = DriveState::SwitchedOn;
        else if (c == 0x06) drive_ = DriveState::ReadyToSwitchOn;
        break;
      default: break;
    }
  }
  const bool halt = (cw & kCwHalt) != 0;
  if (halt && !halt_) {  // stop the reference where it is
    q_from_ = q_to_ = q_ref_;
    v_from_ = v_to_ = 0.0;
  }
  halt_ = halt;
  if (drive_ == DriveState::OperationEnabled && mode_ == Mode::Homing && bit4_edge) {
    homing_active_ = true;
    homing_attained_ = false;
    if (homing_method_ == 35 || homing_method_ == 37 || homing_speed_counts_s_ == 0) {  // current position is home
      runSecondary(SecondaryState::SetEncoder);
      encoder_offset_rad_ = home_offset_counts_ / counts_per_rad_ - plantQ();
      homing_active_ = false;
      homing_attained_ = homed_ = true;
      restartFromMeasured();
    }
  }
  last_cw_ = cw;
  updatePrimary();
}

void MotorNode::hold() {
  q_from_ = q_to_;
  v_from_ = v_to_ = 0.0;
}

void MotorNode::latchSetpoint(std::int32_t target_counts) {
  const std::int32_t t = std::clamp(target_counts, limit_min_counts_, limit_max_counts_);
  q_from_ = q_ref_;
  v_from_ = v_ref_;
  q_to_ = t / counts_per_rad_;
  v_to_ = cubic_ ? v_ff_pending_ : 0.0;
  segment_t_ = 0.0;
}

void MotorNode::onControlword(const CanFrame& f, std::vector<CanFrame>& out) {
  if (nmt_ != NmtState::Operational || f.len < 2) return;
  controlword(getU16(f.data), out);
  sendStatusIfChanged(out, false);
}

void MotorNode::onRpdo(const CanFrame& f, std::vector<CanFrame>& out) {
  if (nmt_ != NmtState::Operational || f.len < 8) return;
  ++counters_.rpdos;
  const std::int32_t target = static_cast<std::int32_t>(getU32(f.data));
  v_ff_pending_ = static_cast<std::int16_t>(getU16(f.data + 4)) * 1e-3;
  tau_ff_pending_ = static_cast<std::int16_t>(getU16(f.data + 6)) * 1e-3 * rated_torque_;
  if (drive_ == DriveState::OperationEnabled) {
    if (mode_ == Mode::CyclicSyncPosition) {
      pending_target_ = target;
      have_pending_target_ = true;
    } else if (mode_ == Mode::InterpolatedPosition && (last_cw_ & kCwOperationModeBit4)) {
      if (ip_count_ >= ip_buffer_size_) {
        ++counters_.ip_overflows;
      } else {
        ip_fifo_[static_cast<std::size_t>((ip_head_ + ip_count_) % ip_buffer_size_)] = target;
        ++ip_count_;
      }
    }
  }
  sendStatusIfChanged(out, false);
}

void MotorNode::pid(double dt, std::vector<CanFrame>& out) {
  segment_t_ += dt;
  double q_dot_ref = 0.0, q_ddot_ref = 0.0;
  // Cubic in CSP only: IP's FIFO set-points carry no velocity of their own, homing moves by ramp.
  const bool cubic = cubic_ && mode_ == Mode::CyclicSyncPosition;
  if (cubic) {
    // Cubic (Hermite) interpolation from (q_from, v_from) to (q_to, v_to) over one period: position
    // and velocity continuous at every set-point; its acceleration times the drive's inertia is a
    // torque feed-forward. Past the period (no new set-point) the reference rests at q_to.
    const double T = period_s_;
    if (segment_t_ <= T + 0.5 * dt) {
      const double s = std::min(segment_t_ / T, 1.0), s2 = s * s, s3 = s2 * s;
      const double dq = q_to_ - q_from_, a0 = T * v_from_, a1 = T * v_to_;
      q_ref_ = q_from_ + (3 * s2 - 2 * s3) * dq + (s3 - 2 * s2 + s) * a0 + (s3 - s2) * a1;
      q_dot_ref = ((6 * s - 6 * s2) * dq + (3 * s2 - 4 * s + 1) * a0 + (3 * s2 - 2 * s) * a1) / T;
      q_ddot_ref = ((6 - 12 * s) * dq + (6 * s - 4) * a0 + (6 * s - 2) * a1) / (T * T);
    } else {
      q_ref_ = q_to_;
    }
  } else {
    const double s = std::min(segment_t_ / period_s_, 1.0);
    q_ref_ = q_from_ + (q_to_ - q_from_) * s;
    q_dot_ref = s < 1.0 ? (q_to_ - q_from_) / period_s_ : 0.0;
  }
  v_ref_ = q_dot_ref;
  const double q = measuredPosition();
  const double q_dot_raw = (q - q_meas_prev_) / dt;
  q_meas_prev_ = q;
  const double alpha = dt / (dt + 1.0 / (2.0 * M_PI * 200.0));  // 200 Hz velocity filter
  q_dot_filtered_ += alpha * (q_dot_raw - q_dot_filtered_);
  const double e = q_ref_ - q;
  const double tau_max = max_torque_permille_ * 1e-3 * rated_torque_;
  integral_ += e * dt;
  if (gains_.ki > 0) integral_ = std::clamp(integral_, -tau_max / gains_.ki, tau_max / gains_.ki);
  double tau = gains_.kp * e + gains_.ki * integral_ + gains_.kd * (q_dot_ref - q_dot_filtered_) + (cubic ? drive_inertia_ * q_ddot_ref : 0.0) + tau_ff_;
  tau = std::clamp(tau, -tau_max, tau_max);
  const double V = motor_.voltageFor(tau, q_dot_filtered_);
  drivePlant(V, dt);
  // Protection (the node's own supervision).
  const double i_meas = fault_ == NodeFault::OverCurrent ? 2.0 * cfg_.motor.current_limit_A : current();
  over_current_s_ = std::abs(i_meas) > cfg_.motor.current_limit_A ? over_current_s_ + dt : 0.0;
  if (over_current_s_ >= cfg_.motor.over_current_time_s) enterFault(kEmcyOverCurrent, out);
  const bool beyond = std::abs(e) * counts_per_rad_ > following_window_counts_;
  following_s_ = beyond ? following_s_ + dt : 0.0;
  if (beyond && following_s_ * 1e3 >= following_timeout_ms_) {
    following_error_bit_ = true;
    enterFault(kEmcyFollowingError, out);
  }
}

void MotorNode::homing(double dt, std::vector<CanFrame>& out) {
  const double dir = cfg_.home_switch_rad >= plantQ() ? 1.0 : -1.0;
  q_to_ = q_from_ = q_ref_ + dir * homing_speed_counts_s_ / counts_per_rad_ * dt;
  v_from_ = v_to_ = 0.0;
  segment_t_ = period_s_;
  pid(dt, out);
  if ((plantQ() - cfg_.home_switch_rad) * dir >= 0.0) {  // the home switch closes
    runSecondary(SecondaryState::SetEncoder);
    encoder_offset_rad_ = home_offset_counts_ / counts_per_rad_ - cfg_.home_switch_rad;
    homing_active_ = false;
    homing_attained_ = homed_ = true;
    restartFromMeasured();
    integral_ = 0.0;
    updatePrimary();
  }
}

void MotorNode::tick(std::vector<CanFrame>& out) {
  ++counters_.primary_ticks[static_cast<std::size_t>(primary_)];
  switch (primary_) {
    case PrimaryState::PidControl: pid(pid_dt_, out); break;
    case PrimaryState::MechanismInit: homing(pid_dt_, out); break;
    case PrimaryState::Idle:
      // H-bridge off: no current, the joint moves under its load and friction.
      drivePlant(motor_.voltageFor(0.0, velocity()), pid_dt_);
      restartFromMeasured();
      break;
  }
  t_s_ += pid_dt_;
  if (fault_ != NodeFault::LostNode) {
    heartbeatIfDue(out);
    sendStatusIfChanged(out, false);
  }
}

void MotorNode::advance(double dt_s, std::vector<CanFrame>& out) {
  const int n = static_cast<int>(std::floor(dt_s / pid_dt_ + 1e-9));
  for (int k = 0; k < n; ++k) tick(out);
}

void MotorNode::sendFeedback(std::vector<CanFrame>& out) {
  sync_pending_ = false;
  if (fault_ == NodeFault::LostNode) return;
  runSecondary(SecondaryState::ReadSensors);
  q_dot_sample_ = q_dot_filtered_;
  tau_sample_ = primary_ == PrimaryState::Idle ? 0.0 : motorTorque();
  if (nmt_ != NmtState::Operational) return;
  std::uint8_t d[8];
  putU32(d, static_cast<std::uint32_t>(encoderCounts()));
  putU16(d + 4, static_cast<std::uint16_t>(static_cast<std::int16_t>(std::clamp(std::lround(q_dot_sample_ * 1e3), -32767L, 32767L))));
  putU16(d + 6, static_cast<std::uint16_t>(static_cast<std::int16_t>(std::clamp(std::lround(tau_sample_ / rated_torque_ * 1e3), -32767L, 32767L))));
  emit(makeFrame(kTpdo1Base + static_cast<std::uint32_t>(cfg_.node), d, 8), out);
}

void MotorNode::onSync(std::vector<CanFrame>& out) {
  ++counters_.syncs;
  auto latch = [&] {
    if (halt_) {
      q_from_ = q_to_ = q_ref_;
      v_from_ = v_to_ = 0.0;
    } else if (mode_ == Mode::CyclicSyncPosition) {
      if (have_pending_target_) latchSetpoint(pending_target_);
      else hold();
      have_pending_target_ = false;
    } else if (mode_ == Mode::InterpolatedPosition && drive_ == DriveState::OperationEnabled && (last_cw_ & kCwOperationModeBit4)) {
      if (ip_count_ > 0) {
        latchSetpoint(ip_fifo_[static_cast<std::size_t>(ip_head_)]);
        ip_head_ = (ip_head_ + 1) % ip_buffer_size_;
        --ip_count_;
      } else {
        ++counters_.ip_underflows;
        hold();
      }
    }
    tau_ff_ = tau_ff_pending_;
  };
  auto sample = [&] { sendFeedback(out); };
  if (lockstep_ && external_) {
    latch();
    sync_pending_ = true;  // the emulator runs the ticks with the plant, then sendFeedback
  } else if (lockstep_) {
    latch();
    advance(period_s_, out);
    if (fault_ != NodeFault::LostNode) sample();
  } else {
    if (fault_ != NodeFault::LostNode) sample();
    latch();
  }
}

bool MotorNode::sdoWrite(std::uint16_t index, std::uint8_t sub, std::uint32_t v, std::uint32_t& abort_code) {
  const auto i32 = static_cast<std::int32_t>(v);
  switch (index) {
    case kProducerHeartbeatTime:
      heartbeat_ms_ = static_cast<std::uint16_t>(v);
      next_heartbeat_s_ = t_s_;
      return true;
    case kPidGains: {
      const double g = sdo::bitsFloat(v);
      if (!std::isfinite(g) || g < 0) { abort_code = sdo::kAbortValueRange; return false; }
      if (sub == 1) gains_.kp = g;
      else if (sub == 2) { gains_.ki = g; integral_ = 0.0; }
      else if (sub == 3) gains_.kd = g;
      else { abort_code = sdo::kAbortNoSubindex; return false; }
      return true;
    }
    case kSetEncoder:
      runSecondary(SecondaryState::SetEncoder);
      encoder_offset_rad_ = i32 / counts_per_rad_ - plantQ();
      restartFromMeasured();
      return true;
    case kModesOfOperation: {
      const auto m = static_cast<std::int8_t>(v);
      if (m != 6 && m != 7 && m != 8) { abort_code = sdo::kAbortValueRange; return false; }
      mode_ = static_cast<Mode>(m);
      ip_head_ = ip_count_ = 0;
      updatePrimary();
      return true;
    }
    case kInterpolationSubMode: {
      const auto m = static_cast<std::int16_t>(v);
      if (m != 0 && m != -2) { abort_code = sdo::kAbortValueRange; return false; }
      cubic_ = m == -2;
      return true;
    }
    case kFollowingErrorWindow: following_window_counts_ = v; return true;
    case kFollowingErrorTimeout: following_timeout_ms_ = static_cast<std::uint16_t>(v); return true;
    case kMaxTorque: max_torque_permille_ = static_cast<std::uint16_t>(std::min<std::uint32_t>(v, 1000)); return true;
    case kSoftwarePositionLimit:
      if (sub == 1) limit_min_counts_ = i32;
      else if (sub == 2) limit_max_counts_ = i32;
      else { abort_code = sdo::kAbortNoSubindex; return false; }
      return true;
    case kHomeOffset: home_offset_counts_ = i32; return true;
    case kHomingMethod: homing_method_ = static_cast<std::int8_t>(v); return true;
    case kHomingSpeed: homing_speed_counts_s_ = v; return true;
    case kInterpolationPeriod: return true;  // the period is the SYNC period of the configuration
    case kInterpolationBuffer:
      if (sub == 6) { ip_head_ = ip_count_ = 0; return true; }  // clear buffer
      abort_code = sdo::kAbortReadOnly;
      return false;
    default: abort_code = sdo::kAbortNoObject; return false;
  }
}

bool MotorNode::sdoRead(std::uint16_t index, std::uint8_t sub, std::uint32_t& v, int& size, std::uint32_t& abort_code) {
  size = 4;
  switch (index) {
    case kErrorRegister: v = drive_ == DriveState::Fault ? 1u : 0u; size = 1; return true;
    case kProducerHeartbeatTime: v = heartbeat_ms_; size = 2; return true;
    case kPidGains:
      if (sub < 1 || sub > 3) { abort_code = sdo::kAbortNoSubindex; return false; }
      v = sdo::floatBits(static_cast<float>(sub == 1 ? gains_.kp : sub == 2 ? gains_.ki : gains_.kd));
      return true;
    case kHomeSwitchReached: v = homed_ ? 1u : 0u; size = 1; return true;
    case kErrorCode: v = error_code_; size = 2; return true;
    case kStatusword: v = statusword(); size = 2; return true;
    case kModesOfOperationDisplay: v = static_cast<std::uint8_t>(mode_); size = 1; return true;
    case kInterpolationSubMode: v = static_cast<std::uint16_t>(static_cast<std::int16_t>(cubic_ ? -2 : 0)); size = 2; return true;
    case kPositionActual: v = static_cast<std::uint32_t>(encoderCounts()); return true;
    case kFollowingErrorWindow: v = following_window_counts_; return true;
    case kMaxTorque: v = max_torque_permille_; size = 2; return true;
    case kHomeOffset: v = static_cast<std::uint32_t>(home_offset_counts_); return true;
    case kInterpolationBuffer:
      if (sub == 2) { v = static_cast<std::uint32_t>(ip_buffer_size_); return true; }
      if (sub == 3) { v = 0; size = 1; return true; }  // FIFO organisation
      if (sub == 4) { v = static_cast<std::uint32_t>(ip_count_); return true; }
      abort_code = sdo::kAbortNoSubindex;
      return false;
    default: abort_code = sdo::kAbortNoObject; return false;
  }
}

void MotorNode::onSdo(const CanFrame& f, std::vector<CanFrame>& out) {
  if (nmt_ == NmtState::Stopped) return;
  const sdo::Message m = sdo::parse(f);
  ++counters_.sdo_requests;
  std::uint32_t abort_code = 0;
  if (m.kind == sdo::Kind::DownloadRequest) {
    runSecondary(SecondaryState::SetParameter);
    if (sdoWrite(m.index, m.sub, m.value, abort_code)) emit(sdo::downloadResponse(cfg_.node, m.index, m.sub), out);
    else emit(sdo::abort(cfg_.node, m.index, m.sub, abort_code, true), out);
  } else if (m.kind == sdo::Kind::UploadRequest) {
    runSecondary(SecondaryState::ReadSensors);
    std::uint32_t v = 0;
    int size = 4;
    if (sdoRead(m.index, m.sub, v, size, abort_code)) emit(sdo::uploadResponse(cfg_.node, m.index, m.sub, v, size), out);
    else emit(sdo::abort(cfg_.node, m.index, m.sub, abort_code, true), out);
  } else if (m.kind != sdo::Kind::Abort) {
    emit(sdo::abort(cfg_.node, m.index, m.sub, 0x05040001 /* command specifier not valid */, true), out);
  }
}

void MotorNode::onNmt(NmtCommand cmd, std::vector<CanFrame>& out) {
  switch (cmd) {
    case NmtCommand::Start:
      nmt_ = NmtState::Operational;
      sendStatusIfChanged(out, true);
      break;
    case NmtCommand::Stop: nmt_ = NmtState::Stopped; break;
    case NmtCommand::PreOperational: nmt_ = NmtState::PreOperational; break;
    case NmtCommand::ResetNode: powerOn(out); break;
    case NmtCommand::ResetCommunication:
      nmt_ = NmtState::PreOperational;
      last_status_sent_ = last_error_sent_ = 0xFFFF;
      emit(makeFrame(kHeartbeatBase + static_cast<std::uint32_t>(cfg_.node), {static_cast<std::uint8_t>(NmtState::BootUp)}), out);
      break;
  }
}

void MotorNode::handle(const CanFrame& f, std::vector<CanFrame>& out) {
  const std::uint32_t id = frameId(f);
  if (fault_ == NodeFault::LostNode) {
    // Powered off: nothing is received; only the mechanism's time goes on (lockstep SYNC).
    if (id == kSyncId && lockstep_) {
      if (external_) sync_pending_ = true;  // its ticks run with the plant's steps
      else advance(period_s_, out);
    }
    return;
  }
  if (id == kNmtId) {
    if (f.len >= 2 && (f.data[1] == 0 || f.data[1] == cfg_.node)) onNmt(static_cast<NmtCommand>(f.data[0]), out);
  } else if (id == kSyncId) {
    onSync(out);
  } else if (id == kRpdo1Base + static_cast<std::uint32_t>(cfg_.node)) {
    onRpdo(f, out);
  } else if (id == kRpdo2Base + static_cast<std::uint32_t>(cfg_.node)) {
    onControlword(f, out);
  } else if (id == kSdoRxBase + static_cast<std::uint32_t>(cfg_.node)) {
    onSdo(f, out);
  }
}

void MotorNode::injectFault(NodeFault f, std::vector<CanFrame>& out) {
  (void)out;
  if (f == NodeFault::FollowingError && fault_ != NodeFault::FollowingError) encoder_offset_rad_ += 2.0 * following_window_counts_ / counts_per_rad_;
  if (f == NodeFault::LostNode) {
    drive_ = DriveState::SwitchOnDisabled;
    nmt_ = NmtState::BootUp;
    heartbeat_ms_ = 0;
    updatePrimary();
  }
  fault_ = f;
}

void MotorNode::clearFault(std::vector<CanFrame>& out) {
  const NodeFault was = fault_;
  if (was == NodeFault::FollowingError) encoder_offset_rad_ -= 2.0 * following_window_counts_ / counts_per_rad_;
  fault_ = NodeFault::None;
  if (was == NodeFault::LostNode) powerOn(out);
}

}  // namespace walk::can
