// The `can` motor backend (can_motors.hpp).
#include "walk/can/can_motors.hpp"

#include <array>

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "walk/can/hub_link.hpp"
#include "walk/can/sdo.hpp"
#include "walk/can/socketcan_transport.hpp"
#include "walk/can/transport_probe.hpp"

namespace walk::can {
namespace {
double steadyNow_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
}  // namespace

CanMotors::CanMotors(const CanConfig& config, int n_joints, CanMotorsOptions options) : config_(config), n_(n_joints), options_(std::move(options)) {
  loads_ = checkBusLoads(config_);
  std::vector<std::unique_ptr<CanTransport>> transports;
  std::shared_ptr<HubLink> link;  // one connection for every bus without SocketCAN
  for (std::size_t b = 0; b < config_.buses.size(); ++b) {
    const BusConfig& bus = config_.buses[b];
    if (!options_.hub_link_address.empty()) {
      std::string why;
      if (!bus.interface.empty() && SocketCanTransport::available(bus.interface, &why)) {
        transports.push_back(std::make_unique<SocketCanTransport>(bus.interface));
        reasons_.push_back(bus.name + ": socketcan " + bus.interface);
        continue;
      }
      if (!link) link = std::make_shared<HubLink>(options_.hub_link_address, static_cast<int>(config_.buses.size()));
      transports.push_back(std::make_unique<HubLinkTransport>(link, static_cast<int>(b), bus.name));
      reasons_.push_back(bus.name + ": user-space link at " + options_.hub_link_address + " bus " + std::to_string(b) + " (SocketCAN not used: " + why + ")");
      continue;
    }
    const std::string hub = b < options_.hub_addresses.size() ? options_.hub_addresses[b] : "@walk-can-" + bus.name;
    TransportChoice c = openTransport(bus.interface, hub, bus.name);
    reasons_.push_back(bus.name + ": " + c.reason);
    transports.push_back(std::move(c.transport));
  }
  init(std::move(transports));
}

CanMotors::CanMotors(const CanConfig& config, int n_joints, std::vector<std::unique_ptr<CanTransport>> transports, CanMotorsOptions options)
    : config_(config), n_(n_joints), options_(std::move(options)) {
  loads_ = checkBusLoads(config_);
  if (transports.size() != config_.buses.size())
    throw std::invalid_argument("CanMotors: " + std::to_string(transports.size()) + " transports for " + std::to_string(config_.buses.size()) + " buses");
  for (std::size_t b = 0; b < transports.size(); ++b) reasons_.push_back(config_.buses[b].name + ": " + (transports[b] ? transports[b]->kind() : "none"));
  init(std::move(transports));
}

Eigen::VectorXd CanMotors::ownServoStiffness() const {
  if (config_.command_gains) return {};
  Eigen::VectorXd kp(n_);
  for (int q = 0; q < n_; ++q) {
    const JointRef r = joints_[static_cast<std::size_t>(q)];
    kp[q] = config_.buses[static_cast<std::size_t>(r.bus)].joints[static_cast<std::size_t>(r.k)].gains.kp;
  }
  return kp;
}

void CanMotors::init(std::vector<std::unique_ptr<CanTransport>> transports) {
  if (!options_.log_path.empty()) log_ = std::make_unique<CandumpWriter>(options_.log_path, config_.log);
  joints_.assign(static_cast<std::size_t>(n_), JointRef{});
  joint_names_.assign(static_cast<std::size_t>(n_), "");
  for (std::size_t b = 0; b < config_.buses.size(); ++b) {
    const BusConfig& bus = config_.buses[b];
    for (std::size_t k = 0; k < bus.joints.size(); ++k) {
      const int q = bus.joints[k].q_index;
      if (q < 0 || q >= n_) throw std::invalid_argument("CanMotors: joint '" + bus.joints[k].joint + "' has index " + std::to_string(q) + " outside 0.." + std::to_string(n_ - 1));
      joints_[static_cast<std::size_t>(q)] = {static_cast<int>(b), static_cast<int>(k)};
      joint_names_[static_cast<std::size_t>(q)] = bus.joints[k].joint;
    }
    masters_.push_back(std::make_unique<CanopenMaster>(bus, config_, std::move(transports[b]), options_.master, log_.get()));
  }
  for (int q = 0; q < n_; ++q)
    if (joints_[static_cast<std::size_t>(q)].bus < 0) throw std::invalid_argument("CanMotors: joint index " + std::to_string(q) + " is on no bus");
  q_last_ = q_hold_ = tau_hold_ = q_cmd_ = tau_cmd_ = Eigen::VectorXd::Zero(n_);
  kp_sent_ = kd_sent_ = Eigen::VectorXd::Constant(n_, -1.0);
  for (int q = 0; q < n_; ++q) {
    const JointRef r = joints_[static_cast<std::size_t>(q)];
    const JointCanConfig& j = config_.buses[static_cast<std::size_t>(r.bus)].joints[static_cast<std::size_t>(r.k)];
    kp_sent_[q] = j.gains.kp;
    kd_sent_[q] = j.gains.kd;
  }
  t0_wall_s_ = steadyNow_s();
}

double CanMotors::time_s() const { return options_.master.lockstep ? cycles_ * config_.control_period_s : steadyNow_s() - t0_wall_s_; }

bool CanMotors::anyAlarm() const {
  for (const auto& m : masters_)
    if (m->anyAlarm()) return true;
  return false;
}

bool CanMotors::allReady() const {
  for (const auto& m : masters_)
    if (!m->allReady()) return false;
  return true;
}

void CanMotors::checkCommand(const hw::JointCommand& c) const {
  if (c.size() != n_ || c.q_dot_target.size() != n_ || c.tau_ff.size() != n_ || c.kp.size() != n_ || c.kd.size() != n_)
    throw std::invalid_argument("CanMotors::write: command for " + std::to_string(c.size()) + " joints, backend has " + std::to_string(n_));
  for (int j = 0; j < n_; ++j) {
    if (!std::isfinite(c.q_target[j]) || !std::isfinite(c.tau_ff[j]) || !std::isfinite(c.q_dot_target[j]))
      throw std::invalid_argument("CanMotors::write: non-finite target of joint " + joint_names_[static_cast<std::size_t>(j)]);
    if (!std::isfinite(c.kp[j]) || c.kp[j] < 0 || !std::isfinite(c.kd[j]) || c.kd[j] < 0)
      throw std::invalid_argument("CanMotors::write: bad gain of joint " + joint_names_[static_cast<std::size_t>(j)] + " (kp " + std::to_string(c.kp[j]) + ", kd " +
                                  std::to_string(c.kd[j]) + ")");
  }
}

void CanMotors::setTargets(const hw::JointCommand& c) {
  const bool hold = safe_stop_ && !following_;
  for (auto& m : masters_) m->setHalt(hold);
  for (int j = 0; j < n_; ++j) {
    const JointRef r = joints_[static_cast<std::size_t>(j)];
    CanopenMaster& m = *masters_[static_cast<std::size_t>(r.bus)];
    if (hold) {
      m.setTarget(r.k, q_hold_[j], tau_hold_[j]);
      continue;
    }
    // Following (or no safe stop): the caller's command, also to a faulted node - a silent node
    // still listens and follows it; a lost node or a drive in Fault ignores it (limp).
    m.setTarget(r.k, c.q_target[j], c.tau_ff[j], c.q_dot_target[j]);
    q_cmd_[j] = c.q_target[j];
    tau_cmd_[j] = c.tau_ff[j];
    if (!config_.command_gains) continue;  // the drives keep the configuration's gains
    if (c.kp[j] != kp_sent_[j] && m.queueSdoWrite(r.k, canopen::kPidGains, 1, sdo::floatBits(static_cast<float>(c.kp[j])), 4)) kp_sent_[j] = c.kp[j];
    if (c.kd[j] != kd_sent_[j] && m.queueSdoWrite(r.k, canopen::kPidGains, 3, sdo::floatBits(static_cast<float>(c.kd[j])), 4)) kd_sent_[j] = c.kd[j];
  }
}

void CanMotors::write(const hw::JointCommand& c) {
  checkCommand(c);
  setTargets(c);
  const double t = time_s();
  for (auto& m : masters_) m->sendCycle(t);
  flushSends();
  ++cycles_;
}

void CanMotors::pushSetpoint(const hw::JointCommand& c) {
  checkCommand(c);
  if (config_.mode != DriveMode::InterpolatedPosition) throw std::logic_error("CanMotors::pushSetpoint: only in interpolated position mode (mode: ip)");
  setTargets(c);
  const double t = time_s();
  for (auto& m : masters_) m->sendSetpoints(t);
  flushSends();
}

void CanMotors::flushSends() {
  // Buses sharing one hub link: the first flush sends the frames of all of them in one packet.
  for (auto& m : masters_) m->transport().flushSends();
}

void CanMotors::updateSafeStop() {
  if (safe_stop_ || !anyAlarm()) return;
  safe_stop_ = true;
  following_ = options_.safe_stop_follows_commands;
  q_hold_ = q_last_;
  tau_hold_.setZero();
  alarm_t_s_ = time_s();
  for (const auto& m : masters_) {
    alarm_text_ = m->alarmText();
    if (!alarm_text_.empty()) break;
  }
}

void CanMotors::read(hw::JointState& s) {
  if (s.size() != n_ || s.q_dot.size() != n_ || s.tau.size() != n_ || static_cast<int>(s.fault.size()) != n_)
    throw std::invalid_argument("CanMotors::read: state for " + std::to_string(s.size()) + " joints, backend has " + std::to_string(n_));
  const double t = time_s();
  std::array<CanopenMaster*, 16> ms{};
  const int nb = std::min<int>(static_cast<int>(masters_.size()), 16);
  for (int b = 0; b < nb; ++b) ms[static_cast<std::size_t>(b)] = masters_[static_cast<std::size_t>(b)].get();
  wait_s_ += CanopenMaster::receiveAll(ms.data(), nb, t);  // one poll() over all buses
  for (std::size_t b = static_cast<std::size_t>(nb); b < masters_.size(); ++b) wait_s_ += masters_[b]->receive(t);
  for (auto& m : masters_) m->supervise(t);
  s.t_s = t;
  for (int j = 0; j < n_; ++j) {
    const JointRef r = joints_[static_cast<std::size_t>(j)];
    const MasterNode& n = masters_[static_cast<std::size_t>(r.bus)]->node(r.k);
    s.q[j] = n.q_rad;
    s.q_dot[j] = n.q_dot_rad_s;
    s.tau[j] = n.tau_Nm;
    std::uint32_t f = hw::kFaultNone;
    if (n.hb_lost || n.stale || !n.have_position || n.phase != NodePhase::Ready) f |= hw::kFaultCommunication;
    if (n.emcy_active || n.drive == canopen::DriveState::Fault) f |= hw::kFaultDrive;
    s.fault[static_cast<std::size_t>(j)] = f;
    if (n.have_position && !n.hb_lost) q_last_[j] = n.q_rad;
  }
  updateSafeStop();
}

bool CanMotors::start(int max_cycles, double min_wall_s) {
  hw::JointState s(n_);
  hw::JointCommand hold(n_);
  for (int q = 0; q < n_; ++q) {
    hold.kp[q] = kp_sent_[q];
    hold.kd[q] = kd_sent_[q];
  }
  const double t0 = steadyNow_s();
  for (int i = 0; i < max_cycles || steadyNow_s() - t0 < min_wall_s; ++i) {
    hold.q_target = q_last_;
    write(hold);
    read(s);
    if (allReady()) return true;
  }
  return false;
}

void CanMotors::holdSafeStop(SafeStopHold at) {
  if (!safe_stop_ || !following_) return;
  following_ = false;
  if (at == SafeStopHold::last_command) {
    q_hold_ = q_cmd_;
    tau_hold_ = tau_cmd_;
  } else {
    q_hold_ = q_last_;
    tau_hold_.setZero();
  }
}

bool CanMotors::acknowledgeFaults() {
  for (auto& m : masters_)
    for (int k = 0; k < m->numNodes(); ++k)
      if (m->node(k).drive == canopen::DriveState::Fault) m->requestFaultReset(k);
  if (anyAlarm() || !allReady() || following_) return false;
  safe_stop_ = false;
  alarm_text_.clear();
  return true;
}

}  // namespace walk::can
