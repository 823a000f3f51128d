// The CANopen master of one bus (canopen_master.hpp).
#include "walk/can/canopen_master.hpp"

#include <poll.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "walk/can/sdo.hpp"

namespace walk::can {

using namespace canopen;

const char* nodePhaseName(NodePhase p) {
  switch (p) {
    case NodePhase::Unknown: return "unknown";
    case NodePhase::WaitBoot: return "waiting for boot-up";
    case NodePhase::Configuring: return "configuring";
    case NodePhase::Starting: return "starting";
    case NodePhase::Enabling: return "enabling";
    case NodePhase::Ready: return "ready";
    case NodePhase::Lost: return "lost";
  }
  return "?";
}

namespace {
double wallNow_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }
double realNow_s() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }
}  // namespace

CanopenMaster::CanopenMaster(const BusConfig& bus, const CanConfig& config, std::unique_ptr<CanTransport> transport, MasterOptions options, CandumpWriter* log)
    : bus_(bus), config_(config), transport_(std::move(transport)), options_(options), log_(log), queue_(512) {
  if (!transport_) throw std::invalid_argument("CanopenMaster: bus " + bus.name + " has no transport");
  by_node_.fill(-1);
  for (const JointCanConfig& j : bus.joints) {
    MasterNode n;
    n.cfg = j;
    n.counts_per_rad = j.motor.countsPerRad();
    n.rated_torque_Nm = j.motor.ratedTorqueNm();
    by_node_[static_cast<std::size_t>(j.node)] = static_cast<int>(nodes_.size());
    nodes_.push_back(n);
  }
}

void CanopenMaster::setTarget(int k, double q_rad, double tau_ff_Nm, double q_dot_ff_rad_s) {
  MasterNode& n = nodes_[static_cast<std::size_t>(k)];
  if (n.phase != NodePhase::Ready) return;
  n.target_counts = static_cast<std::int32_t>(std::lround(q_rad * n.counts_per_rad));
  n.tau_ff_permille = static_cast<std::int16_t>(std::clamp(std::lround(tau_ff_Nm / n.rated_torque_Nm * 1e3), -32767L, 32767L));
  n.v_ff_mrad_s = static_cast<std::int16_t>(std::clamp(std::lround(q_dot_ff_rad_s * 1e3), -32767L, 32767L));
}

bool CanopenMaster::queueSdoWrite(int k, std::uint16_t index, std::uint8_t sub, std::uint32_t value, int size) {
  MasterNode& n = nodes_[static_cast<std::size_t>(k)];
  if (size < 1 || size > 4) throw std::invalid_argument("queueSdoWrite: size " + std::to_string(size) + " outside 1..4");
  if (n.sdo_count == static_cast<int>(n.sdo_ring.size())) return false;
  n.sdo_ring[static_cast<std::size_t>((n.sdo_head + n.sdo_count) % n.sdo_ring.size())] = {index, sub, value, static_cast<std::int8_t>(size)};
  ++n.sdo_count;
  return true;
}

bool CanopenMaster::queueSdoRead(int k, std::uint16_t index, std::uint8_t sub) {
  MasterNode& n = nodes_[static_cast<std::size_t>(k)];
  if (n.sdo_count == static_cast<int>(n.sdo_ring.size())) return false;
  n.sdo_ring[static_cast<std::size_t>((n.sdo_head + n.sdo_count) % n.sdo_ring.size())] = {index, sub, 0, 0};
  ++n.sdo_count;
  return true;
}

void CanopenMaster::queueFrame(const CanFrame& f) {
  if (!queue_.push(f)) ++stats_.send_queue_full;
}

void CanopenMaster::flush() {
  // Hand the queue to the transport in batches (one sendmmsg on the user-space bus); bulk frames
  // only while the controller is idle, one at a time.
  constexpr int kBatch = 64;
  CanFrame batch[kBatch];
  Priority prio[kBatch];
  for (;;) {
    int n = 0;
    bool bulk = false;
    while (n < kBatch && !bulk && queue_.pop(batch[n], prio[n], n == 0 && transport_->txIdle())) {
      bulk = prio[n] == Priority::Bulk;
      ++n;
    }
    if (n == 0) return;
    const int sent = transport_->sendBatch(batch, n);
    for (int i = 0; i < sent; ++i) {
      ++stats_.tx_frames;
      if (log_) log_->write(realNow_s(), bus_.name.c_str(), batch[i]);
    }
    if (sent < n) {  // keep the rest, in order, for the next flush
      for (int i = n - 1; i >= sent; --i) queue_.pushFront(batch[i], prio[i]);
      return;
    }
  }
}

void CanopenMaster::configure(MasterNode& n, double now_s) {
  const int k = by_node_[static_cast<std::size_t>(n.cfg.node)];
  n.sdo_count = 0;
  n.sdo_in_flight = false;
  n.phase = NodePhase::Configuring;
  n.controlword_sent = false;
  n.have_status = n.have_position = false;
  n.hb_monitoring = false;
  const double cpr = n.counts_per_rad;
  queueSdoWrite(k, kProducerHeartbeatTime, 0, static_cast<std::uint32_t>(std::lround(config_.heartbeat_period_s * 1e3)), 2);
  const bool ip = config_.mode == DriveMode::InterpolatedPosition;
  queueSdoWrite(k, kModesOfOperation, 0, static_cast<std::uint8_t>(ip ? Mode::InterpolatedPosition : Mode::CyclicSyncPosition), 1);
  queueSdoWrite(k, kInterpolationSubMode, 0,
                static_cast<std::uint16_t>(static_cast<std::int16_t>(config_.interpolation == CspInterpolation::Cubic ? -2 : 0)), 2);
  queueSdoWrite(k, kPidGains, 1, sdo::floatBits(static_cast<float>(n.cfg.gains.kp)), 4);
  queueSdoWrite(k, kPidGains, 2, sdo::floatBits(static_cast<float>(n.cfg.gains.ki)), 4);
  queueSdoWrite(k, kPidGains, 3, sdo::floatBits(static_cast<float>(n.cfg.gains.kd)), 4);
  queueSdoWrite(k, kSoftwarePositionLimit, 1, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(n.cfg.q_min_rad * cpr))), 4);
  queueSdoWrite(k, kSoftwarePositionLimit, 2, static_cast<std::uint32_t>(static_cast<std::int32_t>(std::lround(n.cfg.q_max_rad * cpr))), 4);
  queueSdoWrite(k, kFollowingErrorWindow, 0, static_cast<std::uint32_t>(std::lround(n.cfg.following_error_rad * cpr)), 4);
  queueSdoWrite(k, kFollowingErrorTimeout, 0, static_cast<std::uint32_t>(std::lround(n.cfg.following_error_time_s * 1e3)), 2);
  if (ip) {
    queueSdoWrite(k, kInterpolationBuffer, 6, 0, 1);
    queueSdoWrite(k, kInterpolationPeriod, 1, static_cast<std::uint32_t>(std::lround(config_.control_period_s * 1e3)), 1);
    queueSdoWrite(k, kInterpolationPeriod, 2, static_cast<std::uint8_t>(-3), 1);
  }
  (void)now_s;
}

void CanopenMaster::sendSdo(MasterNode& n, double now_s) {
  if (n.sdo_in_flight || n.sdo_count == 0 || n.phase == NodePhase::Lost || n.phase == NodePhase::WaitBoot || n.phase == NodePhase::Unknown) return;
  const SdoRequest& r = n.sdo_ring[static_cast<std::size_t>(n.sdo_head)];
  queueFrame(r.size > 0 ? sdo::downloadRequest(n.cfg.node, r.index, r.sub, r.value, r.size) : sdo::uploadRequest(n.cfg.node, r.index, r.sub));
  n.sdo_in_flight = true;
  n.sdo_sent_s = now_s;
}

std::uint16_t CanopenMaster::controlwordFor(MasterNode& n) {
  std::uint16_t cw;
  if (n.drive == DriveState::Fault) {
    // Fault reset acts on the rising edge of bit 7: never two resets in a row.
    cw = (n.fault_reset_requested && !(n.last_controlword & kCwFaultReset)) ? kCwFaultReset : kCwShutdown;
    if (cw == kCwFaultReset) n.fault_reset_requested = false;
    return cw;
  }
  n.fault_reset_requested = false;
  if (!n.have_position) return kCwShutdown;  // enable only once the actual position is known
  cw = controlwordTowardsEnabled(n.drive);
  if (cw == kCwEnableOperation && config_.mode == DriveMode::InterpolatedPosition && n.phase == NodePhase::Ready) cw |= kCwOperationModeBit4;
  if (halt_ && n.phase == NodePhase::Ready) cw |= kCwHalt;
  return cw;
}

void CanopenMaster::rpdo(MasterNode& n) {
  if (n.phase != NodePhase::Enabling && n.phase != NodePhase::Ready) return;
  if (n.phase != NodePhase::Ready) {  // hold at the actual position while enabling
    n.target_counts = n.position_counts;
    n.tau_ff_permille = 0;
    n.v_ff_mrad_s = 0;
  }
  // RPDO2 (controlword) is event-driven: sent when it changes, and every cycle until the drive is
  // enabled and ready (a node that rebooted or faulted needs the sequence again) - not cyclic.
  const std::uint16_t cw = controlwordFor(n);
  const bool settled = n.phase == NodePhase::Ready && n.drive != DriveState::Fault;
  if (!n.controlword_sent || cw != n.last_controlword || !settled) {
    std::uint8_t c[2];
    putU16(c, cw);
    queueFrame(makeFrame(kRpdo2Base + static_cast<std::uint32_t>(n.cfg.node), c, 2));
    n.controlword_sent = true;
  }
  n.last_controlword = cw;
  std::uint8_t d[8];
  putU32(d, static_cast<std::uint32_t>(n.target_counts));
  putU16(d + 4, static_cast<std::uint16_t>(n.v_ff_mrad_s));
  putU16(d + 6, static_cast<std::uint16_t>(n.tau_ff_permille));
  queueFrame(makeFrame(kRpdo1Base + static_cast<std::uint32_t>(n.cfg.node), d, 8));
}

void CanopenMaster::sendSetpoints(double now_s) {
  (void)now_s;
  for (MasterNode& n : nodes_)
    if (n.phase == NodePhase::Ready) rpdo(n);
  flush();
}

void CanopenMaster::sendCycle(double now_s) {
  if (!reset_sent_) {
    queueFrame(makeFrame(kNmtId, {static_cast<std::uint8_t>(NmtCommand::ResetCommunication), 0}));
    reset_sent_ = true;
    for (MasterNode& n : nodes_) {
      n.phase = NodePhase::WaitBoot;
      n.last_boot_request_s = now_s;
    }
  }
  for (MasterNode& n : nodes_) {
    if (n.phase == NodePhase::WaitBoot && now_s - n.last_boot_request_s > options_.boot_retry_s) {
      queueFrame(makeFrame(kNmtId, {static_cast<std::uint8_t>(NmtCommand::ResetCommunication), static_cast<std::uint8_t>(n.cfg.node)}));
      n.last_boot_request_s = now_s;
    }
    if (n.phase == NodePhase::Configuring && n.sdo_count == 0 && !n.sdo_in_flight) {
      queueFrame(makeFrame(kNmtId, {static_cast<std::uint8_t>(NmtCommand::Start), static_cast<std::uint8_t>(n.cfg.node)}));
      n.phase = NodePhase::Starting;
    }
    if (n.phase == NodePhase::Starting && n.have_status) n.phase = NodePhase::Enabling;
    if (n.phase == NodePhase::Enabling && n.drive == DriveState::OperationEnabled && n.have_position) {
      n.phase = NodePhase::Ready;
      n.target_counts = n.position_counts;
      if (!n.hb_monitoring) {  // the heartbeat consumer starts once the node runs
        n.hb_monitoring = config_.heartbeat_period_s > 0;
        n.last_heartbeat_s = now_s;
      }
    }
    if (n.phase == NodePhase::Ready && n.drive != DriveState::OperationEnabled) n.phase = NodePhase::Enabling;
    rpdo(n);
  }
  queueFrame(makeFrame(kSyncId, nullptr, 0));
  for (MasterNode& n : nodes_) sendSdo(n, now_s);
  ++stats_.cycles;
  tpdo_this_cycle_ = 0;
  for (MasterNode& n : nodes_) n.fresh = false;
  flush();
}

bool CanopenMaster::waitingForNodes() const {
  for (const MasterNode& n : nodes_) {
    const bool live = !n.hb_lost && !n.stale && n.phase != NodePhase::Lost && n.phase != NodePhase::WaitBoot && n.phase != NodePhase::Unknown;
    if (!live) continue;
    if (n.sdo_in_flight) return true;
    // NMT start goes out ahead of the SYNC (alarm class): from then on every SYNC gets a TPDO1.
    const bool operational = n.phase == NodePhase::Starting || n.phase == NodePhase::Enabling || n.phase == NodePhase::Ready;
    if (operational && !n.fresh) return true;
  }
  return false;
}

void CanopenMaster::handle(const CanFrame& f, double now_s) {
  ++stats_.rx_frames;
  if (log_) log_->write(realNow_s(), bus_.name.c_str(), f);
  const std::uint32_t id = frameId(f);
  const std::uint32_t fc = functionCode(id);
  const int node_id = nodeOf(id);
  if (node_id == 0) return;  // NMT / SYNC of another master
  const int k = by_node_[static_cast<std::size_t>(node_id)];
  if (k < 0) return;
  MasterNode& n = nodes_[static_cast<std::size_t>(k)];
  if (fc == kTpdo1Base && f.len >= 8) {
    n.position_counts = static_cast<std::int32_t>(getU32(f.data));
    n.q_rad = n.position_counts / n.counts_per_rad;
    n.q_dot_rad_s = static_cast<std::int16_t>(getU16(f.data + 4)) * 1e-3;
    n.tau_Nm = static_cast<std::int16_t>(getU16(f.data + 6)) * 1e-3 * n.rated_torque_Nm;
    n.have_position = n.fresh = true;
    n.stale = false;
    ++tpdo_this_cycle_;
    ++stats_.tpdo1;
  } else if (fc == kTpdo2Base && f.len >= 4) {
    n.statusword = getU16(f.data);
    n.error_code = getU16(f.data + 2);
    n.drive = driveState(n.statusword);
    n.have_status = true;
  } else if (fc == kHeartbeatBase && f.len >= 1) {
    ++stats_.heartbeats;
    n.last_heartbeat_s = now_s;
    n.nmt_reported = f.data[0];
    const bool was_lost = n.hb_lost;
    n.hb_lost = false;
    if (f.data[0] == static_cast<std::uint8_t>(NmtState::BootUp)) {
      ++stats_.boots;
      n.drive = DriveState::NotReadyToSwitchOn;
      configure(n, now_s);
    } else if (was_lost && n.phase == NodePhase::Lost) {
      n.phase = f.data[0] == static_cast<std::uint8_t>(NmtState::Operational) ? NodePhase::Enabling : NodePhase::WaitBoot;
    }
  } else if (fc == kEmcyBase && f.len >= 2) {
    ++stats_.emcy;
    n.emcy_code = getU16(f.data);
    n.emcy_active = n.emcy_code != kEmcyNoError;
    if (n.emcy_active) n.emcy_at_s = now_s;
  } else if (fc == kSdoTxBase) {
    if (!n.sdo_in_flight) return;
    const sdo::Message m = sdo::parse(f);
    const SdoRequest& r = n.sdo_ring[static_cast<std::size_t>(n.sdo_head)];
    if (m.index != r.index || m.sub != r.sub) return;
    if (m.kind == sdo::Kind::Abort) {
      ++n.sdo_aborts;
      n.last_abort_code = m.value;
    } else {
      ++n.sdo_done;
      if (m.kind == sdo::Kind::UploadResponse) n.last_read_value = m.value;
    }
    n.sdo_head = (n.sdo_head + 1) % static_cast<int>(n.sdo_ring.size());
    --n.sdo_count;
    n.sdo_in_flight = false;
  }
}

int CanopenMaster::drain(double now_s) {
  int total = 0;
  for (int n; (n = transport_->receiveBatch(rx_, rx_t_, kRxBatch)) > 0;) {
    for (int i = 0; i < n; ++i) handle(rx_[i], now_s);
    total += n;
    if (n < kRxBatch) break;  // the socket was empty: no second (empty) recvmmsg
  }
  return total;
}

void CanopenMaster::markStale() {
  ++stats_.lockstep_timeouts;
  for (MasterNode& n : nodes_)
    if (!n.fresh && (n.phase == NodePhase::Starting || n.phase == NodePhase::Enabling || n.phase == NodePhase::Ready)) n.stale = true;  // not waited for until it speaks again
}

void CanopenMaster::continueSdo(double now_s) {
  // SDO responses may have freed a node for its next request.
  bool more = false;
  for (MasterNode& n : nodes_) {
    if (!n.sdo_in_flight && n.sdo_count > 0) {
      sendSdo(n, now_s);
      more = true;
    }
  }
  if (more) flush();
}

double CanopenMaster::receive(double now_s) {
  CanopenMaster* self = this;
  return receiveAll(&self, 1, now_s);
}

double CanopenMaster::receiveAll(CanopenMaster* const* masters, int n_masters, double now_s) {
  constexpr int kMaxBuses = 16;
  if (n_masters > kMaxBuses) {  // more buses than one poll set: one after the other
    double waited = 0.0;
    for (int k = 0; k < n_masters; k += kMaxBuses) waited += receiveAll(masters + k, std::min(kMaxBuses, n_masters - k), now_s);
    return waited;
  }
  double waited_s = 0.0;
  const double start = wallNow_s();
  std::array<std::uint64_t, kMaxBuses> rx_before{};
  std::array<double, kMaxBuses> rest_deadline{};
  std::array<bool, kMaxBuses> waiting{};
  std::array<pollfd, kMaxBuses> fds{};
  for (int k = 0; k < n_masters; ++k) masters[k]->transport_->flushSends();  // a held-back SYNC goes out before we wait for its answers
  for (int k = 0; k < n_masters; ++k) {
    rx_before[static_cast<std::size_t>(k)] = masters[k]->stats_.rx_frames;
    rest_deadline[static_cast<std::size_t>(k)] = -1.0;
    // A bus that waits for its nodes is read when poll() says so (right after the SYNC nothing
    // is there yet: no empty recvmmsg); the others are drained once.
    waiting[static_cast<std::size_t>(k)] = masters[k]->options_.lockstep && masters[k]->waitingForNodes();
    if (!waiting[static_cast<std::size_t>(k)]) masters[k]->drain(now_s);
  }
  for (;;) {
    // Frames already in user space (a shared link read them with another bus's): no system call.
    for (bool more = true; more;) {
      more = false;
      for (int k = 0; k < n_masters; ++k) {
        const auto K = static_cast<std::size_t>(k);
        if (!waiting[K] || !masters[k]->transport_->rxPending()) continue;
        masters[k]->drain(now_s);
        waiting[K] = masters[k]->waitingForNodes();
        more = true;
      }
    }
    const double now = wallNow_s();
    int n_fds = 0;
    double next_deadline = 1e300;
    for (int k = 0; k < n_masters; ++k) {
      const auto K = static_cast<std::size_t>(k);
      if (!waiting[K]) continue;
      CanopenMaster& m = *masters[k];
      const bool answered = m.stats_.rx_frames > rx_before[K];
      if (answered && rest_deadline[K] < 0) rest_deadline[K] = now + m.options_.lockstep_rest_timeout_s;
      const double deadline = answered ? rest_deadline[K] : start + m.options_.lockstep_timeout_s;
      if (now >= deadline) {
        m.markStale();
        waiting[K] = false;
        continue;
      }
      next_deadline = std::min(next_deadline, deadline);
      const int fd = m.transport_->fd();
      bool listed = false;  // buses sharing one connection share one poll entry
      for (int i = 0; i < n_fds && !listed; ++i) listed = fds[static_cast<std::size_t>(i)].fd == fd;
      if (!listed) fds[static_cast<std::size_t>(n_fds++)] = {fd, POLLIN, 0};
    }
    if (n_fds == 0) break;
    const int ms = static_cast<int>(std::ceil(std::max(0.0, next_deadline - now) * 1e3));
    const int ready = poll(fds.data(), static_cast<nfds_t>(n_fds), ms);
    waited_s += wallNow_s() - now;  // blocked for the nodes (and the hub): not the master's own time
    if (ready <= 0) continue;       // deadlines are checked above
    for (int i = 0; i < n_fds; ++i) {
      if (!(fds[static_cast<std::size_t>(i)].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      // One read per connection: the first bus waiting on it reads the socket; frames of the
      // other buses of a shared link land in their inboxes (rxPending, above).
      for (int k = 0; k < n_masters; ++k) {
        const auto K = static_cast<std::size_t>(k);
        CanopenMaster& m = *masters[k];
        if (!waiting[K] || m.transport_->fd() != fds[static_cast<std::size_t>(i)].fd) continue;
        m.drain(now_s);
        waiting[K] = m.waitingForNodes();
        break;
      }
    }
  }
  for (int k = 0; k < n_masters; ++k) masters[k]->continueSdo(now_s);
  for (int k = 0; k < n_masters; ++k) masters[k]->transport_->flushSends();
  return waited_s;
}

void CanopenMaster::supervise(double now_s) {
  const double consumer_s = config_.heartbeat_timeout_factor * config_.heartbeat_period_s;
  for (MasterNode& n : nodes_) {
    if (n.hb_monitoring && !n.hb_lost && now_s - n.last_heartbeat_s > consumer_s + 1e-9) {
      n.hb_lost = true;
      n.hb_lost_at_s = now_s;
      n.phase = NodePhase::Lost;
      n.sdo_in_flight = false;
      n.sdo_count = 0;
    }
    if (n.sdo_in_flight && now_s - n.sdo_sent_s > options_.sdo_timeout_s) {
      ++n.sdo_timeouts;
      n.last_abort_code = sdo::kAbortTimeout;
      n.sdo_head = (n.sdo_head + 1) % static_cast<int>(n.sdo_ring.size());
      --n.sdo_count;
      n.sdo_in_flight = false;
    }
  }
}

bool CanopenMaster::allReady() const {
  for (const MasterNode& n : nodes_)
    if (n.phase != NodePhase::Ready) return false;
  return true;
}

bool CanopenMaster::anyAlarm() const {
  for (const MasterNode& n : nodes_)
    if (n.alarm()) return true;
  return false;
}

std::string CanopenMaster::alarmText() const {
  for (const MasterNode& n : nodes_) {
    char buf[256];
    if (n.hb_lost) {
      std::snprintf(buf, sizeof buf, "bus %s node %d (joint %s): no heartbeat since t = %.3f s (consumer time %.3f s), alarm at t = %.3f s", bus_.name.c_str(), n.cfg.node,
                    n.cfg.joint.c_str(), n.last_heartbeat_s, config_.heartbeat_timeout_factor * config_.heartbeat_period_s, n.hb_lost_at_s);
      return buf;
    }
    if (n.emcy_active || n.drive == DriveState::Fault) {
      std::snprintf(buf, sizeof buf, "bus %s node %d (joint %s): EMCY 0x%04X (%s), drive %s", bus_.name.c_str(), n.cfg.node, n.cfg.joint.c_str(), n.emcy_code,
                    emcyName(n.emcy_code), driveStateName(n.drive));
      return buf;
    }
  }
  return "";
}

}  // namespace walk::can
