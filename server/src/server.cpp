#include "walk/server/server.hpp"

#include "walk/server/loop_clock.hpp"

#include <dds/dds.h>

#include <spdlog/spdlog.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <unordered_map>

#include "walk/gait/gait_limits.hpp"

#include "walk/server/control_authority.hpp"
#include "walk/server/dds_convert.hpp"
#include "walk/server/dds_domain.hpp"
#include "walk/server/dds_security.hpp"
#include "walk/server/identity_check.hpp"
#include "walk/server/dds_take.hpp"
#include "walk/server/plan_topic.hpp"
#include "walk/server/topics.hpp"

namespace walk::server {
namespace {

void check(dds_entity_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error("DDS: " + what + " failed: " + dds_strretcode(e));
}

struct QosPtr {
  explicit QosPtr(dds_qos_t* q) : q(q) {}
  ~QosPtr() { dds_delete_qos(q); }
  dds_qos_t* q;
};

// A reply written by the request thread (a refusal before the control loop): the client id in
// full, however long, so that a client recognises the refusal of an over-long id.
struct OutReply {
  std::string client_id, reason;
  std::uint64_t seq = 0;
  std::uint8_t kind = 0;
  double t_s = 0.0;
};

// Event-queue slots kept free for what the session emits in a cycle (status, alarms).
constexpr std::size_t kEventReserve = 256;

// Token bucket of one client (participant).
struct RateBucket {
  double tokens = 0.0, last_s = 0.0;
  std::uint64_t refused = 0;
};

}  // namespace

struct Server::Dds {
  dds_entity_t participant = 0, waitset = 0, stop_guard = 0;
  dds_entity_t r_scenario = 0, r_route = 0, r_footsteps = 0, r_terrain = 0, r_command = 0;
  dds_entity_t w_reply = 0, w_footstep = 0, w_walking = 0, w_scenario = 0, w_state = 0, w_alarm = 0, w_plan = 0;
  SpscQueue<ReceivedRequest> requests;
  SpscQueue<std::uint64_t> lost_participants{256};
  EventQueue events{4096};
  std::unique_ptr<SpscQueue<StateSample>> states;  // sized for the robot
  SpscQueue<ScenarioInfo> scenarios{16};
  SpscQueue<PlanSnapshot> plans{16};  // control thread -> writer thread (the plan message is made there)
  SpscQueue<OutReply> rejects{1 << 15};  // request thread -> writer thread
  std::atomic<std::uint64_t> holder_publication{0}, holder_participant{0};
  std::atomic<double> pelvis_x{0.0}, pelvis_y{0.0};  // the latest state sample's pelvis (route work bound)
  std::atomic<std::uint32_t> out_seq{0}, state_seq{0};
  std::atomic<bool> writer_stop{false};  // bumped with every push for the writer thread (atomic wait)
  // The idle lockstep loop waits here for a request (never taken on the real-time path).
  std::mutex work_mutex;
  std::condition_variable work_cv;
  bool work_pending = false;
  ControlAuthority authority;  // control thread only
  // Request thread only: writer -> participant, and the per-participant rate limit.
  std::unordered_map<std::uint64_t, std::uint64_t> participant_of;
  std::unordered_map<std::string, std::uint64_t> participant_ids;  // participant GUID -> local id (1, 2, ...)
  std::unordered_map<std::uint64_t, std::string> identity_of;      // local id -> authenticated identity (security)
  bool secured = false;
  std::string identity_ca_pem;  // security: the CA a declared certificate must chain to
  std::unordered_map<std::uint64_t, RateBucket> buckets;
  walk_msg_dds__RobotState_ state_scratch{};

  explicit Dds(std::size_t request_capacity) : requests(request_capacity) {}
  ~Dds() {
    if (participant > 0) dds_delete(participant);
  }
  dds_entity_t readers[5] = {};
};

Server::Server(const ServerOptions& options) : options_(options) {
  if (!validRobotName(options_.robot))
    throw std::runtime_error("robot name '" + options_.robot +
                             "' is not a ROS 2 name token (letters, digits, '_', starting with a letter)");
  if (!(options_.state_rate_hz > 0.0) || !std::isfinite(options_.state_rate_hz))
    throw std::runtime_error("state_rate_hz must be positive");
  std::string identity_ca_pem;
  if (!options_.security_dir.empty()) {
    const SecurityIdentity id = loadSecurityIdentity(options_.security_dir);
    if (id.role != "server")
      throw std::runtime_error("security identity '" + id.dir + "' has role '" + id.role +
                               "': walk-server needs an identity of role server (walk-security issue DIR server NAME)");
    ensureDomain(options_.domain_id, composeDdsConfig(options_.dds_config, &id));
    std::ifstream ca(id.dir + "/identity_ca.pem");
    std::ostringstream text;
    text << ca.rdbuf();
    identity_ca_pem = text.str();
  } else {
    ensureDomain(options_.domain_id, options_.dds_config);
  }
  dds_ = std::make_unique<Dds>(options_.request_queue_capacity);
  dds_->secured = !options_.security_dir.empty();
  dds_->identity_ca_pem = std::move(identity_ca_pem);
  SessionOptions so = options_.session;
  so.async_planning = options_.clock == ClockMode::realtime;  // never stall the real-time loop
  if (options_.clock == ClockMode::realtime) so.motor_backend.thread_fifo_priority = realtimeFifoPriority();
  so.world_bound_m = options_.limits.world_bound_m;
  so.world_bound_z_m = options_.limits.world_bound_z_m;
  session_ = std::make_unique<Session>(so, dds_->events);
  limits_ = robotValidationLimits(gait::gaitLimitsFromModel(session_->model()), options_.limits);
  installDdsLogLimiter();
  dds_->states = std::make_unique<SpscQueue<StateSample>>(16, StateSample(session_->model().nq()));
  clock_ = std::make_unique<LoopClock>(options_.clock, session_->controlPeriod_s());

  Dds& d = *dds_;
  d.participant = dds_create_participant(options_.domain_id, nullptr, nullptr);
  check(d.participant, "create participant on domain " + std::to_string(options_.domain_id) +
                           (d.secured ? " with DDS Security (identity " + options_.security_dir +
                                            "; Cyclone's log above says which file it refused)"
                                      : std::string()));
  const std::string& robot = options_.robot;
  auto topic = [&](const dds_topic_descriptor_t* desc, const char* name) {
    const dds_entity_t t = dds_create_topic(d.participant, desc, topics::name(robot, name).c_str(), nullptr, nullptr);
    check(t, std::string("create topic ") + topics::name(robot, name));
    return t;
  };
  {
    QosPtr q(topics::requestReaderQos());
    auto reader = [&](const dds_topic_descriptor_t* desc, const char* name) {
      const dds_entity_t r = dds_create_reader(d.participant, topic(desc, name), q.q, nullptr);
      check(r, std::string("create reader ") + name);
      return r;
    };
    d.r_scenario = reader(&walk_msg_dds__LoadScenario__desc, topics::kScenarioRequest);
    d.r_route = reader(&walk_msg_dds__Route__desc, topics::kRouteRequest);
    d.r_footsteps = reader(&walk_msg_dds__FootstepDataList__desc, topics::kFootstepRequest);
    d.r_terrain = reader(&walk_msg_dds__TerrainEdit__desc, topics::kTerrainRequest);
    d.r_command = reader(&walk_msg_dds__Command__desc, topics::kCommandRequest);
  }
  auto writer = [&](const dds_topic_descriptor_t* desc, const char* name, dds_qos_t* qos) {
    QosPtr q(qos);
    const dds_entity_t w = dds_create_writer(d.participant, topic(desc, name), q.q, nullptr);
    check(w, std::string("create writer ") + name);
    return w;
  };
  d.w_reply = writer(&walk_msg_dds__Reply__desc, topics::kReply, topics::replyWriterQos());
  d.w_footstep = writer(&walk_msg_dds__FootstepStatus__desc, topics::kFootstepStatus, topics::statusWriterQos());
  d.w_walking = writer(&walk_msg_dds__WalkingStatus__desc, topics::kWalkingStatus, topics::statusWriterQos());
  d.w_scenario = writer(&walk_msg_dds__ScenarioInfo__desc, topics::kScenario, topics::scenarioWriterQos());
  d.w_state = writer(&walk_msg_dds__RobotState__desc, topics::kState, topics::stateWriterQos());
  d.w_alarm = writer(&walk_msg_dds__Alarm__desc, topics::kAlarm, topics::alarmWriterQos());
  d.w_plan = writer(&walk_msg_dds__FootstepPlan__desc, topics::kPlan, topics::planWriterQos());

  d.waitset = dds_create_waitset(d.participant);
  check(d.waitset, "create waitset");
  const dds_entity_t readers[5] = {d.r_scenario, d.r_route, d.r_footsteps, d.r_terrain, d.r_command};
  for (int i = 0; i < 5; ++i) {
    d.readers[i] = readers[i];
    const dds_entity_t rc = dds_create_readcondition(readers[i], DDS_ANY_STATE);
    check(rc, "create read condition");
    check(dds_waitset_attach(d.waitset, rc, readers[i]), "attach read condition");
  }
  d.stop_guard = dds_create_guardcondition(d.participant);
  check(d.stop_guard, "create guard condition");
  check(dds_waitset_attach(d.waitset, d.stop_guard, 0), "attach guard condition");
}

Server::~Server() { stop(); }

void Server::start() {
  if (running_.exchange(true)) return;
  stop_ = false;
  dds_->writer_stop = false;
  writer_thread_ = std::thread([this] { writerLoop(); });
  state_thread_ = std::thread([this] { stateLoop(); });
  dds_thread_ = std::thread([this] { ddsLoop(); });
  control_thread_ = std::thread([this] { controlLoop(); });
}

void Server::stop() {
  if (!running_.load()) return;
  stop_ = true;
  if (dds_) {
    dds_set_guardcondition(dds_->stop_guard, true);
    {
      std::lock_guard<std::mutex> lock(dds_->work_mutex);
      dds_->work_pending = true;
    }
    dds_->work_cv.notify_one();
  }
  if (control_thread_.joinable()) control_thread_.join();
  if (dds_thread_.joinable()) dds_thread_.join();
  dds_->writer_stop = true;
  wakeWriter();
  dds_->state_seq.fetch_add(1);
  dds_->state_seq.notify_one();
  if (writer_thread_.joinable()) writer_thread_.join();
  if (state_thread_.joinable()) state_thread_.join();
  running_ = false;
}

void Server::wakeWriter() {
  dds_->out_seq.fetch_add(1, std::memory_order_release);
  dds_->out_seq.notify_one();
}

bool Server::idle() const {
  if (session_->planning()) return false;
  const std::uint8_t m = session_->mode();
  return m == robot_mode::kStanding || m == robot_mode::kFallen || m == robot_mode::kPaused;
}

LoopStats Server::loopStats() const { return clock_->stats(); }

void Server::handle(ReceivedRequest& r) {
  Dds& d = *dds_;
  const RequestHeader& h = headerOf(r.request);
  ReplyTo to;
  to.client_id.set(h.client_id);
  to.seq = h.seq;
  to.kind = static_cast<std::uint8_t>(kindOf(r.request));
  to.valid = true;
  HandlerResult result;
  const WriterIdentity writer{r.participant_handle, r.publication_handle, r.identity};
  const std::string holder_before = d.authority.holderIdentity();
  // A change of the identity in control goes to the writer thread before the reply (replies name it).
  auto holderChanged = [&] {
    if (d.authority.holderIdentity() == holder_before) return;
    Event c;
    c.type = Event::Type::control;
    c.text.set(d.authority.holderIdentity());
    if (Event* slot = d.events.beginPush()) {
      *slot = c;
      d.events.commitPush();
    }
  };
  if (const auto* c = std::get_if<CommandRequest>(&r.request)) {
    switch (c->command) {
      case command::kPing: break;
      case command::kTakeControl: result.reason = d.authority.take(h.client_id, writer); break;
      case command::kReleaseControl: result.reason = d.authority.release(h.client_id, writer); break;
      default:
        result.reason = d.authority.authorize(h.client_id, writer);
        if (!result.reason) {
          if (c->command == command::kPause) result = session_->pause(r.arrival_s);
          else if (c->command == command::kResume) result = session_->resume(r.arrival_s, to);
          else if (c->command == command::kRun) result = session_->run(r.arrival_s, to);
          else result = session_->abort(r.arrival_s);
        }
    }
  } else {
    result.reason = d.authority.authorize(h.client_id, writer);
    if (!result.reason) {
      if (const auto* s = std::get_if<LoadScenarioRequest>(&r.request)) result = session_->loadScenario(*s);
      else if (const auto* rt = std::get_if<RouteRequest>(&r.request)) result = session_->route(*rt, r.arrival_s, to);
      else if (const auto* f = std::get_if<FootstepRequest>(&r.request)) result = session_->footsteps(*f, r.arrival_s, to);
      else if (const auto* t = std::get_if<TerrainEditRequest>(&r.request)) result = session_->terrainEdit(*t, r.arrival_s);
    }
  }
  holderChanged();
  if (result.deferred) return;  // the session replies when the plan is ready or rejected
  const std::optional<std::string>& reason = result.reason;
  Event e;
  e.type = Event::Type::reply;
  e.t_s = session_->time();
  e.client_id = to.client_id;
  e.seq = h.seq;
  e.request_kind = to.kind;
  e.accepted = !reason;
  e.text.set(reason ? *reason : std::string("accepted"));
  if (Event* slot = d.events.beginPush()) {
    *slot = e;
    d.events.commitPush();
  }
}

void Server::controlLoop() {
  Dds& d = *dds_;
  const double period = session_->controlPeriod_s();
  const std::uint64_t state_every =
      std::max<std::uint64_t>(1, static_cast<std::uint64_t>(std::floor(1.0 / (options_.state_rate_hz * period) + 1e-9)));
  clock_->start();
  ReceivedRequest r;
  std::uint64_t lost = 0;
  bool plan_pending = false;
  while (!stop_.load(std::memory_order_relaxed)) {
    // Between cycles: requests, control authority, queued plans, the scenario topic.
    while (d.lost_participants.pop(lost))
      if (d.authority.participantLost(lost)) {
        counters_.writers_lost++;
        Event c;
        c.type = Event::Type::control;  // control is free
        if (Event* slot = d.events.beginPush()) {
          *slot = c;
          d.events.commitPush();
        }
      }
    // A request is taken only while its reply (and the session's events of a cycle) fit in the
    // event queue: the rest wait in the request queue, and when that is full the request thread
    // refuses new ones as busy. No reply is ever dropped for a full event queue.
    bool handled = false;
    while (d.events.size() + kEventReserve < d.events.capacity() && d.requests.pop(r)) {
      handle(r);
      handled = true;
    }
    // Replies go out now, not after the cycle (whose beginCycle may run a lockstep follow-up job:
    // the joint velocity check of a walk just handed over).
    if (handled) wakeWriter();
    d.holder_publication.store(d.authority.holderWriter().publication, std::memory_order_relaxed);
    d.holder_participant.store(d.authority.holderWriter().participant, std::memory_order_relaxed);
    session_->beginCycle();
    if (session_->scenarioChanged()) {
      ScenarioInfo info = session_->scenarioInfo();
      d.scenarios.push(std::move(info));
    }
    // The plan walked now: a shared pointer to the gait and the steps' sides (planInfo on the
    // writer thread); a full queue keeps it pending for the next cycle.
    plan_pending = session_->planChanged() || plan_pending;
    if (plan_pending) {
      PlanSnapshot plan = session_->planSnapshot();
      plan_pending = !d.plans.push(std::move(plan));
    }
    // The control step.
    session_->step();
    if (session_->cycle() % state_every == 0) {
      if (StateSample* slot = d.states->beginPush()) {
        session_->fillState(*slot);
        d.pelvis_x.store(slot->X_WPelvis.p.x(), std::memory_order_relaxed);
        d.pelvis_y.store(slot->X_WPelvis.p.y(), std::memory_order_relaxed);
        d.states->commitPush();
        d.state_seq.fetch_add(1, std::memory_order_release);
        d.state_seq.notify_one();
      }
    }
    wakeWriter();
    sim_time_s_.store(session_->time(), std::memory_order_relaxed);
    cycles_.store(session_->cycle(), std::memory_order_relaxed);
    clock_->waitNextCycle();
    if (options_.clock == ClockMode::lockstep && d.requests.empty() && idle()) {
      // Nothing to simulate but standing: wait up to one period of wall time for a request.
      std::unique_lock<std::mutex> lock(d.work_mutex);
      d.work_cv.wait_for(lock, std::chrono::duration<double>(period), [&] { return d.work_pending; });
      d.work_pending = false;
    }
  }
}

void Server::ddsLoop() {
  Dds& d = *dds_;
  dds_attach_t triggered[8];
  auto reject = [&](const RequestHeader& h, RequestKind kind, std::string reason) {
    OutReply o{h.client_id, std::move(reason), h.seq, static_cast<std::uint8_t>(kind),
               sim_time_s_.load(std::memory_order_relaxed)};
    if (!d.rejects.push(std::move(o))) counters_.replies_failed++;
    wakeWriter();
  };
  // The participant of the writer that sent a sample (cached per writer).
  auto participantOf = [&](dds_entity_t reader, std::uint64_t publication) -> std::uint64_t {
    auto it = d.participant_of.find(publication);
    if (it != d.participant_of.end()) return it->second;
    std::uint64_t p = 0;
    if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication)) {
      // The participant's GUID (16 bytes) numbered in the order the server met it.
      const std::string guid(reinterpret_cast<const char*>(ep->participant_key.v), sizeof ep->participant_key.v);
      p = d.participant_ids.try_emplace(guid, d.participant_ids.size() + 1).first->second;
      if (d.secured && !d.identity_of.count(p)) {
        // The authenticated identity: the certificate the writer declares, accepted only when its
        // subject gives the participant's GUID (identity_check.hpp).
        void* ud = nullptr;
        size_t ud_size = 0;
        std::optional<std::string> subject;
        if (ep->qos && dds_qget_userdata(ep->qos, &ud, &ud_size))
          subject = verifiedSubject(ep->participant_key.v, ud, ud_size, d.identity_ca_pem);
        dds_free(ud);
        d.identity_of.emplace(p, subject ? *subject : unnamedIdentity(ep->participant_key.v));
      }
      dds_builtintopic_free_endpoint(ep);
    }
    if (p != 0) d.participant_of.emplace(publication, p);
    return p;
  };
  const double rate = options_.client_rate_hz, burst = std::max(1.0, options_.client_burst);
  auto rateLimited = [&](std::uint64_t client, double now_s) {
    if (!(rate > 0.0)) return false;
    auto [it, fresh] = d.buckets.try_emplace(client);
    RateBucket& b = it->second;
    if (fresh) b.tokens = burst;
    else b.tokens = std::min(burst, b.tokens + rate * (now_s - b.last_s));
    b.last_s = now_s;
    if (b.tokens < 1.0) {
      ++b.refused;
      return true;
    }
    b.tokens -= 1.0;
    return false;
  };
  bool pushed = false;
  auto accept = [&](dds_entity_t reader, Request&& req, const dds_sample_info_t& info) {
    counters_.requests++;
    const double now_s = monotonicSeconds();
    const std::uint64_t participant = participantOf(reader, info.publication_handle);
    if (rateLimited(participant != 0 ? participant : info.publication_handle, now_s)) {
      counters_.rejected_rate++;
      char text[160];
      std::snprintf(text, sizeof text,
                    "rate limit: more than %.0f requests/s (burst %.0f) from this client's DDS participant; send it later",
                    rate, burst);
      reject(headerOf(req), kindOf(req), text);
      return;
    }
    auto reason = validate(req, limits_);
    if (!reason)
      if (const auto* route = std::get_if<RouteRequest>(&req))
        reason = checkRouteWork(*route, d.pelvis_x.load(std::memory_order_relaxed),
                                d.pelvis_y.load(std::memory_order_relaxed), limits_);
    if (reason) {
      counters_.rejected_invalid++;
      reject(headerOf(req), kindOf(req), std::move(*reason));
      return;
    }
    ReceivedRequest rr{std::move(req), info.publication_handle, participant, {}, now_s};
    if (d.secured)
      if (auto it = d.identity_of.find(participant); it != d.identity_of.end()) rr.identity = it->second;
    if (!d.requests.push(std::move(rr))) {
      counters_.rejected_busy++;
      reject(headerOf(rr.request), kindOf(rr.request), "server busy: the request queue is full, send it again");
      return;
    }
    pushed = true;
  };
  // A writer that never sent a request is not known and cannot hold control.
  auto lost = [&](std::uint64_t publication) {
    auto it = d.participant_of.find(publication);
    if (it == d.participant_of.end()) return;
    d.lost_participants.push(std::uint64_t{it->second});
    d.participant_of.erase(it);
  };
  std::int64_t last_holder_check = 0, last_log = monotonicNanoseconds();
  std::uint64_t logged_rate = 0, logged_invalid = 0;
  while (!stop_.load(std::memory_order_relaxed)) {
    dds_waitset_wait(d.waitset, triggered, 8, DDS_MSECS(10));
    pushed = false;
    takeAll<walk_msg_dds__LoadScenario_>(d.r_scenario, [&](const auto& m, const auto& i) { accept(d.r_scenario, fromDds(m), i); });
    takeAll<walk_msg_dds__Route_>(d.r_route, [&](const auto& m, const auto& i) { accept(d.r_route, fromDds(m), i); });
    takeAll<walk_msg_dds__FootstepDataList_>(d.r_footsteps, [&](const auto& m, const auto& i) { accept(d.r_footsteps, fromDds(m), i); });
    takeAll<walk_msg_dds__TerrainEdit_>(d.r_terrain, [&](const auto& m, const auto& i) { accept(d.r_terrain, fromDds(m), i); });
    takeAll<walk_msg_dds__Command_>(d.r_command, [&](const auto& m, const auto& i) { accept(d.r_command, fromDds(m), i); });
    if (pushed) {
      {
        std::lock_guard<std::mutex> lock(d.work_mutex);
        d.work_pending = true;
      }
      d.work_cv.notify_one();
    }

    // Writers that went away (deleted, unmatched, or liveliness lapsed).
    for (dds_entity_t reader : d.readers) {
      dds_liveliness_changed_status_t l{};
      if (dds_get_liveliness_changed_status(reader, &l) == DDS_RETCODE_OK &&
          (l.not_alive_count_change > 0 || l.alive_count_change < 0))
        lost(std::uint64_t{l.last_publication_handle});
      dds_subscription_matched_status_t m{};
      if (dds_get_subscription_matched_status(reader, &m) == DDS_RETCODE_OK && m.current_count_change < 0)
        lost(std::uint64_t{m.last_publication_handle});
    }
    const std::int64_t now = monotonicNanoseconds();
    const std::uint64_t holder = d.holder_publication.load(std::memory_order_relaxed);
    if (holder != 0 && now - last_holder_check > 100'000'000) {
      last_holder_check = now;
      bool matched = false;
      for (dds_entity_t reader : d.readers) {
        if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, holder)) {
          matched = true;
          dds_builtintopic_free_endpoint(ep);
          break;
        }
      }
      if (!matched) d.lost_participants.push(d.holder_participant.load(std::memory_order_relaxed));
    }
    // Refused traffic is logged as counts per interval, never a line per request.
    if (now - last_log > 10'000'000'000LL) {
      last_log = now;
      const std::uint64_t r = counters_.rejected_rate.load(), v = counters_.rejected_invalid.load();
      if (r != logged_rate || v != logged_invalid)
        spdlog::warn("walk-server: in the last 10 s {} requests refused as invalid, {} by the rate limit", v - logged_invalid,
                     r - logged_rate);
      logged_rate = r;
      logged_invalid = v;
    }
  }
}

void Server::stateLoop() {
  Dds& d = *dds_;
  std::uint32_t seen = d.state_seq.load(std::memory_order_acquire);
  for (;;) {
    while (StateSample* s = d.states->front()) {
      writeState(d.w_state, *s, d.state_scratch);
      counters_.states_published++;
      d.states->commitPop();
    }
    if (d.writer_stop.load()) break;
    d.state_seq.wait(seen, std::memory_order_acquire);
    seen = d.state_seq.load(std::memory_order_acquire);
  }
}

void Server::writerLoop() {
  Dds& d = *dds_;
  auto written = [&](dds_return_t rc) {
    if (rc != DDS_RETCODE_OK) counters_.replies_failed++;
  };
  std::uint32_t seen = d.out_seq.load(std::memory_order_acquire);
  FixedText<512> holder;  // the identity in control as of the last event (security; "" otherwise)
  holder.set("");
  for (;;) {
    while (Event* e = d.events.front()) {
      switch (e->type) {
        case Event::Type::reply:
          (e->accepted ? counters_.accepted : counters_.rejected_state)++;
          written(writeReply(d.w_reply, *e, holder.c_str()));
          break;
        case Event::Type::control: holder = e->text; break;
        case Event::Type::footstep: written(writeFootstepStatus(d.w_footstep, *e)); break;
        case Event::Type::walking: written(writeWalkingStatus(d.w_walking, *e)); break;
        case Event::Type::alarm: written(writeAlarm(d.w_alarm, *e)); break;
      }
      d.events.commitPop();
    }
    OutReply o;
    while (d.rejects.pop(o)) {
      walk_msg_dds__Reply_ m{o.client_id.data(), o.seq, o.kind, false, o.reason.data(), o.t_s, const_cast<char*>(holder.c_str())};
      written(dds_write(d.w_reply, &m));
    }
    ScenarioInfo info;
    while (d.scenarios.pop(info)) writeScenario(d.w_scenario, info);
    PlanSnapshot plan;
    while (d.plans.pop(plan)) {
      try {
        written(writePlan(d.w_plan, planInfo(plan)));
      } catch (const std::exception& e) {
        counters_.replies_failed++;
        spdlog::error("walk-server: plan {} not published: {}", plan.plan_id, e.what());
      }
    }
    if (d.writer_stop.load()) break;
    d.out_seq.wait(seen, std::memory_order_acquire);
    seen = d.out_seq.load(std::memory_order_acquire);
  }
}

}  // namespace walk::server
