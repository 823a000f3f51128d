#include "walk/server/server.hpp"

#include <dds/dds.h>

#include <cmath>
#include <stdexcept>

#include "walk/server/control_authority.hpp"
#include "walk/server/dds_convert.hpp"
#include "walk/server/dds_domain.hpp"
#include "walk/server/dds_take.hpp"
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

}  // namespace

struct Server::Dds {
  dds_entity_t participant = 0, waitset = 0, stop_guard = 0;
  dds_entity_t r_scenario = 0, r_route = 0, r_footsteps = 0, r_terrain = 0, r_command = 0;
  dds_entity_t w_reply = 0, w_footstep = 0, w_walking = 0, w_scenario = 0, w_state = 0, w_alarm = 0;
  SpscQueue<ReceivedRequest> requests;
  SpscQueue<std::uint64_t> lost_writers{256};
  EventQueue events{4096};
  std::unique_ptr<SpscQueue<StateSample>> states;  // sized for the robot
  SpscQueue<ScenarioInfo> scenarios{16};
  std::atomic<std::uint64_t> holder_handle{0};
  ControlAuthority authority;  // control thread only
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
  ensureDomain(options_.domain_id, options_.dds_config);
  dds_ = std::make_unique<Dds>(options_.request_queue_capacity);
  SessionOptions so = options_.session;
  so.async_planning = options_.clock == ClockMode::realtime;  // never stall the real-time loop
  session_ = std::make_unique<Session>(so, dds_->events);
  dds_->states = std::make_unique<SpscQueue<StateSample>>(16, StateSample(session_->model().nq()));
  clock_ = std::make_unique<LoopClock>(options_.clock, session_->controlPeriod_s());

  Dds& d = *dds_;
  d.participant = dds_create_participant(options_.domain_id, nullptr, nullptr);
  check(d.participant, "create participant on domain " + std::to_string(options_.domain_id));
  const std::string& robot = options_.robot;
  auto topic = [&](const dds_topic_descriptor_t* desc, const char* name) {
    const dds_entity_t t = dds_create_topic(d.participant, desc, topics::name(robot, name).c_str(), nullptr, nullptr);
    check(t, std::string("create topic ") + topics::name(robot, name));
    return t;
  };
  {
    QosPtr q(topics::requestQos());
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
  d.w_reply = writer(&walk_msg_dds__Reply__desc, topics::kReply, topics::replyQos());
  d.w_footstep = writer(&walk_msg_dds__FootstepStatus__desc, topics::kFootstepStatus, topics::statusQos());
  d.w_walking = writer(&walk_msg_dds__WalkingStatus__desc, topics::kWalkingStatus, topics::statusQos());
  d.w_scenario = writer(&walk_msg_dds__ScenarioInfo__desc, topics::kScenario, topics::scenarioQos());
  d.w_state = writer(&walk_msg_dds__RobotState__desc, topics::kState, topics::stateQos());
  d.w_alarm = writer(&walk_msg_dds__Alarm__desc, topics::kAlarm, topics::alarmQos());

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
  dds_thread_ = std::thread([this] { ddsLoop(); });
  control_thread_ = std::thread([this] { controlLoop(); });
}

void Server::stop() {
  if (!running_.load()) return;
  stop_ = true;
  if (dds_) dds_set_guardcondition(dds_->stop_guard, true);
  if (control_thread_.joinable()) control_thread_.join();
  if (dds_thread_.joinable()) dds_thread_.join();
  running_ = false;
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
  if (const auto* c = std::get_if<CommandRequest>(&r.request)) {
    switch (c->command) {
      case command::kPing: break;
      case command::kTakeControl: result.reason = d.authority.take(h.client_id, r.publication_handle); break;
      case command::kReleaseControl: result.reason = d.authority.release(h.client_id); break;
      default:
        result.reason = d.authority.authorize(h.client_id, r.publication_handle);
        if (!result.reason) {
          if (c->command == command::kPause) result = session_->pause(r.arrival_s);
          else if (c->command == command::kResume) result = session_->resume(r.arrival_s, to);
          else if (c->command == command::kRun) result = session_->run(r.arrival_s, to);
          else result = session_->abort(r.arrival_s);
        }
    }
  } else {
    result.reason = d.authority.authorize(h.client_id, r.publication_handle);
    if (!result.reason) {
      if (const auto* s = std::get_if<LoadScenarioRequest>(&r.request)) result = session_->loadScenario(*s);
      else if (const auto* rt = std::get_if<RouteRequest>(&r.request)) result = session_->route(*rt, r.arrival_s, to);
      else if (const auto* f = std::get_if<FootstepRequest>(&r.request)) result = session_->footsteps(*f, r.arrival_s, to);
      else if (const auto* t = std::get_if<TerrainEditRequest>(&r.request)) result = session_->terrainEdit(*t, r.arrival_s);
    }
  }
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
  (reason ? counters_.rejected_state : counters_.accepted)++;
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
  while (!stop_.load(std::memory_order_relaxed)) {
    // Between cycles: requests, control authority, queued plans, the scenario topic.
    while (d.lost_writers.pop(lost))
      if (d.authority.writerLost(lost)) counters_.writers_lost++;
    while (d.requests.pop(r)) handle(r);
    d.holder_handle.store(d.authority.holderHandle(), std::memory_order_relaxed);
    session_->beginCycle();
    if (session_->scenarioChanged()) {
      ScenarioInfo info = session_->scenarioInfo();
      d.scenarios.push(std::move(info));
    }
    // The control step.
    session_->step();
    if (session_->cycle() % state_every == 0) {
      if (StateSample* slot = d.states->beginPush()) {
        session_->fillState(*slot);
        d.states->commitPush();
      }
    }
    sim_time_s_.store(session_->time(), std::memory_order_relaxed);
    cycles_.store(session_->cycle(), std::memory_order_relaxed);
    clock_->waitNextCycle();
  }
}

void Server::ddsLoop() {
  Dds& d = *dds_;
  dds_attach_t triggered[8];
  const std::string& robot = options_.robot;
  (void)robot;
  auto reject = [&](const RequestHeader& h, RequestKind kind, const std::string& reason) {
    Event e;
    e.type = Event::Type::reply;
    e.t_s = sim_time_s_.load(std::memory_order_relaxed);
    e.client_id.set(h.client_id);
    e.seq = h.seq;
    e.request_kind = static_cast<std::uint8_t>(kind);
    e.accepted = false;
    e.text.set(reason);
    writeReply(d.w_reply, e);
  };
  auto accept = [&](Request&& req, const dds_sample_info_t& info) {
    counters_.requests++;
    if (auto reason = validate(req, options_.limits)) {
      counters_.rejected_invalid++;
      reject(headerOf(req), kindOf(req), *reason);
      return;
    }
    ReceivedRequest rr{std::move(req), info.publication_handle, monotonicSeconds()};
    if (!d.requests.push(std::move(rr))) {
      counters_.rejected_busy++;
      reject(headerOf(rr.request), kindOf(rr.request), "server busy: the request queue is full, send it again");
    }
  };
  std::int64_t last_holder_check = 0;
  while (!stop_.load(std::memory_order_relaxed)) {
    dds_waitset_wait(d.waitset, triggered, 8, DDS_MSECS(1));
    takeAll<walk_msg_dds__LoadScenario_>(d.r_scenario, [&](const auto& m, const auto& i) { accept(fromDds(m), i); });
    takeAll<walk_msg_dds__Route_>(d.r_route, [&](const auto& m, const auto& i) { accept(fromDds(m), i); });
    takeAll<walk_msg_dds__FootstepDataList_>(d.r_footsteps, [&](const auto& m, const auto& i) { accept(fromDds(m), i); });
    takeAll<walk_msg_dds__TerrainEdit_>(d.r_terrain, [&](const auto& m, const auto& i) { accept(fromDds(m), i); });
    takeAll<walk_msg_dds__Command_>(d.r_command, [&](const auto& m, const auto& i) { accept(fromDds(m), i); });

    // Writers that went away (deleted, unmatched, or liveliness lapsed).
    for (dds_entity_t reader : d.readers) {
      dds_liveliness_changed_status_t l{};
      if (dds_get_liveliness_changed_status(reader, &l) == DDS_RETCODE_OK &&
          (l.not_alive_count_change > 0 || l.alive_count_change < 0))
        d.lost_writers.push(std::uint64_t{l.last_publication_handle});
      dds_subscription_matched_status_t m{};
      if (dds_get_subscription_matched_status(reader, &m) == DDS_RETCODE_OK && m.current_count_change < 0)
        d.lost_writers.push(std::uint64_t{m.last_publication_handle});
    }
    const std::int64_t now = monotonicNanoseconds();
    const std::uint64_t holder = d.holder_handle.load(std::memory_order_relaxed);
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
      if (!matched) d.lost_writers.push(std::uint64_t{holder});
    }

    // Outbound.
    while (Event* e = d.events.front()) {
      switch (e->type) {
        case Event::Type::reply: writeReply(d.w_reply, *e); break;
        case Event::Type::footstep: writeFootstepStatus(d.w_footstep, *e); break;
        case Event::Type::walking: writeWalkingStatus(d.w_walking, *e); break;
        case Event::Type::alarm: writeAlarm(d.w_alarm, *e); break;
      }
      d.events.commitPop();
    }
    while (StateSample* s = d.states->front()) {
      writeState(d.w_state, *s, d.state_scratch);
      counters_.states_published++;
      d.states->commitPop();
    }
    ScenarioInfo info;
    while (d.scenarios.pop(info)) writeScenario(d.w_scenario, info);
  }
}

}  // namespace walk::server
