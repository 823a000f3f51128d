// The motor-node emulator (node_emulator.hpp).
#include "walk/can/node_emulator.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include <poll.h>

#include "walk/can/canopen.hpp"

namespace walk::can {

NodeEmulator::NodeEmulator(const CanConfig& config, EmulatorOptions options) : config_(config), options_(options) {
  bus_nodes_.resize(config.buses.size());
  transports_.resize(config.buses.size());
  outbox_.resize(config.buses.size());
  int max_q = -1;
  for (std::size_t b = 0; b < config.buses.size(); ++b) {
    for (const JointCanConfig& j : config.buses[b].joints) {
      if (j.q_index < 0) throw std::invalid_argument("NodeEmulator: joint '" + j.joint + "' has no q_index (call resolveJoints first)");
      bus_nodes_[b].push_back(static_cast<int>(nodes_.size()));
      nodes_.push_back({static_cast<int>(b), MotorNode(j, config, options.lockstep, options.pid_rate_hz, options.physics_substeps)});
      max_q = std::max(max_q, j.q_index);
    }
    outbox_[b].reserve(4 * config.buses[b].joints.size() + 16);
  }
  by_joint_.assign(static_cast<std::size_t>(max_q + 1), -1);
  for (std::size_t k = 0; k < nodes_.size(); ++k) by_joint_[static_cast<std::size_t>(nodes_[k].node.config().q_index)] = static_cast<int>(k);
}

void NodeEmulator::attach(int bus, std::unique_ptr<CanTransport> transport) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (bus < 0 || bus >= static_cast<int>(transports_.size())) throw std::out_of_range("NodeEmulator: bus " + std::to_string(bus) + " not in the configuration");
  transports_[static_cast<std::size_t>(bus)] = std::move(transport);
}

void NodeEmulator::flush(int bus) {
  auto& out = outbox_[static_cast<std::size_t>(bus)];
  CanTransport* t = transports_[static_cast<std::size_t>(bus)].get();
  int done = 0;
  const int n = static_cast<int>(out.size());
  for (int attempt = 0; t && done < n && attempt < 100; ++attempt) done += t->sendBatch(out.data() + done, n - done);
  out.clear();
}

void NodeEmulator::sendStaged() {
  for (const auto& t : transports_)
    if (t) t->flushSends();
}

void NodeEmulator::attachPlant(ExternalPlant& plant) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!options_.lockstep) throw std::invalid_argument("NodeEmulator::attachPlant: an external plant needs lockstep (free running has no common clock)");
  const double step = plant.stepTime_s();
  const double ticks = step * options_.pid_rate_hz;
  const double steps = config_.control_period_s / step;
  if (!(step > 0.0) || std::abs(ticks - std::round(ticks)) > 1e-6 || std::round(ticks) < 1 || std::abs(steps - std::round(steps)) > 1e-6 || std::round(steps) < 1)
    throw std::invalid_argument("NodeEmulator::attachPlant: plant step " + std::to_string(step) + " s must be a whole number of PID ticks (" +
                                std::to_string(options_.pid_rate_hz) + " Hz) and divide the control period " + std::to_string(config_.control_period_s) + " s");
  ticks_per_plant_step_ = static_cast<int>(std::lround(ticks));
  plant_steps_per_period_ = static_cast<int>(std::lround(steps));
  for (Entry& e : nodes_) e.node.setExternalPlant(&plant.joint(e.node.config().q_index));
  plant_ = &plant;
}

std::uint64_t NodeEmulator::plantCycles() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return plant_cycles_;
}

void NodeEmulator::runPlantCycleIfSynced() {
  if (!plant_ || nodes_.empty()) return;
  for (const Entry& e : nodes_)
    if (!e.node.syncPending()) return;
  for (int s = 0; s < plant_steps_per_period_; ++s) {
    for (int t = 0; t < ticks_per_plant_step_; ++t)
      for (Entry& e : nodes_) e.node.tickExternal(outbox_[static_cast<std::size_t>(e.bus)]);
    plant_->step();
  }
  for (Entry& e : nodes_) e.node.sendFeedback(outbox_[static_cast<std::size_t>(e.bus)]);
  ++plant_cycles_;
  for (int b = 0; b < static_cast<int>(transports_.size()); ++b) flush(b);
}

void NodeEmulator::powerOn() {
  std::lock_guard<std::mutex> lock(mutex_);
  for (Entry& e : nodes_) e.node.powerOn(outbox_[static_cast<std::size_t>(e.bus)]);
  for (int b = 0; b < static_cast<int>(transports_.size()); ++b) flush(b);
  sendStaged();
}

int NodeEmulator::pollOnce(double timeout_s) {
  // One poll entry per connection (the buses of a hub link share one); none when frames already
  // wait in user space.
  fds_.clear();
  bool pending = false;
  for (const auto& t : transports_) {
    if (!t) continue;
    pending = pending || t->rxPending();
    bool listed = false;
    for (const pollfd& p : fds_) listed = listed || p.fd == t->fd();
    if (!listed) fds_.push_back({t->fd(), POLLIN, 0});
  }
  poll(fds_.data(), fds_.size(), pending || timeout_s <= 0 ? 0 : static_cast<int>(timeout_s * 1e3 + 0.999));
  std::lock_guard<std::mutex> lock(mutex_);
  int handled = 0;
  if (!options_.lockstep) {  // free running: whole PID ticks of the wall time since the last poll
    const double now = std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
    if (last_wall_s_ >= 0) {
      const double pid_dt = 1.0 / options_.pid_rate_hz;
      const double dt = std::min(now - last_wall_s_, 0.05);
      const double whole = std::floor(dt / pid_dt) * pid_dt;
      for (Entry& e : nodes_) e.node.advance(whole, outbox_[static_cast<std::size_t>(e.bus)]);
      last_wall_s_ = now - (dt - whole);
    } else {
      last_wall_s_ = now;
    }
  }
  for (std::size_t b = 0; b < transports_.size(); ++b) {
    CanTransport* t = transports_[b].get();
    if (!t) continue;
    pollfd* p = nullptr;
    for (pollfd& q : fds_)
      if (q.fd == t->fd()) p = &q;
    const bool readable = p && (p->revents & (POLLIN | POLLHUP | POLLERR));
    if (!readable && !t->rxPending()) continue;  // no system call for a bus with nothing to read
    if (p) p->revents = 0;                       // a shared link's socket is read once per round
    CanFrame rx[64];
    double ts[64];
    for (int n; (n = t->receiveBatch(rx, ts, 64)) > 0;) {
      for (int i = 0; i < n; ++i) {
        const CanFrame& f = rx[i];
        ++handled;
        const std::uint32_t id = frameId(f);
        if (id == canopen::kNmtId || id == canopen::kSyncId) {
          for (int k : bus_nodes_[b]) nodes_[static_cast<std::size_t>(k)].node.handle(f, outbox_[b]);
        } else {
          const int node = canopen::nodeOf(id);
          for (int k : bus_nodes_[b])
            if (nodes_[static_cast<std::size_t>(k)].node.nodeId() == node) nodes_[static_cast<std::size_t>(k)].node.handle(f, outbox_[b]);
        }
      }
      flush(static_cast<int>(b));
      if (n < 64) break;  // the bus had no more (no empty read of the socket)
    }
    flush(static_cast<int>(b));
  }
  runPlantCycleIfSynced();
  sendStaged();  // the answers of every bus: one packet on a hub link
  return handled;
}

void NodeEmulator::run(std::stop_token stop) {
  while (!stop.stop_requested()) pollOnce(0.005);
}

NodeEmulator::Entry& NodeEmulator::entry(int q_index) {
  if (q_index < 0 || q_index >= static_cast<int>(by_joint_.size()) || by_joint_[static_cast<std::size_t>(q_index)] < 0)
    throw std::out_of_range("NodeEmulator: joint index " + std::to_string(q_index) + " is on no bus");
  return nodes_[static_cast<std::size_t>(by_joint_[static_cast<std::size_t>(q_index)])];
}

const NodeEmulator::Entry& NodeEmulator::entry(int q_index) const { return const_cast<NodeEmulator*>(this)->entry(q_index); }

void NodeEmulator::setLoadTorque(int q_index, double tau_Nm) {
  std::lock_guard<std::mutex> lock(mutex_);
  entry(q_index).node.setLoadTorque(tau_Nm);
}

void NodeEmulator::setMechanismPosition(int q_index, double q_rad, double encoder_error_rad) {
  std::lock_guard<std::mutex> lock(mutex_);
  entry(q_index).node.setMechanismPosition(q_rad, encoder_error_rad);
}

void NodeEmulator::injectFault(int q_index, NodeFault fault) {
  std::lock_guard<std::mutex> lock(mutex_);
  Entry& e = entry(q_index);
  e.node.injectFault(fault, outbox_[static_cast<std::size_t>(e.bus)]);
  flush(e.bus);
  sendStaged();
}

void NodeEmulator::clearFault(int q_index) {
  std::lock_guard<std::mutex> lock(mutex_);
  Entry& e = entry(q_index);
  e.node.clearFault(outbox_[static_cast<std::size_t>(e.bus)]);
  flush(e.bus);
  sendStaged();
}

NodeSnapshot NodeEmulator::snapshot(int q_index) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const Entry& e = entry(q_index);
  const MotorNode& n = e.node;
  NodeSnapshot s;
  s.bus = e.bus;
  s.node = n.nodeId();
  s.q_index = q_index;
  s.t_s = n.time_s();
  s.q_true_rad = n.truePosition();
  s.q_measured_rad = n.measuredPosition();
  s.q_ref_rad = n.reference();
  s.q_dot_rad_s = n.velocity();
  s.current_A = n.current();
  s.tau_Nm = n.motorTorque();
  s.primary = n.primary();
  s.last_secondary = n.lastSecondary();
  s.drive = n.driveState();
  s.nmt = n.nmtState();
  s.statusword = n.statusword();
  s.error_code = n.errorCode();
  s.ip_buffer_level = n.ipBufferLevel();
  s.homed = n.homed();
  s.fault = n.injectedFault();
  s.counters = n.counters();
  return s;
}

std::vector<int> NodeEmulator::jointIndices() const {
  std::vector<int> out;
  for (const Entry& e : nodes_) out.push_back(e.node.config().q_index);
  return out;
}

}  // namespace walk::can
