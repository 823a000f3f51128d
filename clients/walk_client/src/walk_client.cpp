// walk::client::Client over walk::server::Client (server/include/walk/server/client.hpp): the
// requests with their replies turned into exceptions, the walk followed by plan id, the topics'
// samples converted to the library's values and handed to the callbacks.
#include "walk/client/walk_client.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <thread>
#include <utility>

#include "walk/server/client.hpp"
#include "walk/server/events.hpp"

namespace walk::client {

namespace ws = walk::server;

RequestRejected::RequestRejected(std::string request, std::string reason)
    : Error(request + " rejected by the server: " + reason), request_(std::move(request)), reason_(std::move(reason)) {}

const char* name(Mode mode) { return ws::robot_mode::name(static_cast<std::uint8_t>(mode)); }
const char* name(AlarmKind kind) { return ws::alarm_kind::name(static_cast<std::uint8_t>(kind)); }
const char* name(WalkStatus status) { return ws::walking_status::name(static_cast<std::uint8_t>(status)); }
const char* name(PlanKind kind) { return ws::plan_kind::name(static_cast<std::uint8_t>(kind)); }
const char* name(WalkEnd end) {
  switch (end) {
    case WalkEnd::completed: return "completed";
    case WalkEnd::aborted: return "aborted";
    case WalkEnd::fell: return "fell";
    case WalkEnd::failed: return "failed";
    case WalkEnd::timed_out: return "timed out";
  }
  return "unknown";
}

namespace {

double nowSeconds() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

Side side(std::uint8_t s) { return s == ws::robot_side::kRight ? Side::right : Side::left; }

WalkStatus walkStatus(std::uint8_t s) { return s <= ws::walking_status::kFailed ? static_cast<WalkStatus>(s) : WalkStatus::unknown; }

AlarmKind alarmKind(std::uint8_t k) { return k <= ws::alarm_kind::kMotorFault ? static_cast<AlarmKind>(k) : AlarmKind::unknown; }

State toState(const ws::StateMsg& m) {
  State s;
  s.t_s = m.t_s;
  s.cycle = m.cycle;
  s.mode = m.mode <= ws::robot_mode::kFallen ? static_cast<Mode>(m.mode) : Mode::standing;
  s.single_support = m.support_phase != 0;
  s.stance_side = side(m.stance_side);
  s.step_index = m.step_index;
  s.steps_total = m.steps_total;
  s.p_WPelvis = m.X_WPelvis.p;
  s.R_WPelvis = m.X_WPelvis.R;
  for (int i = 0; i < 2; ++i) {
    s.p_WSole[i] = m.X_WSole[i].p;
    s.R_WSole[i] = m.X_WSole[i].R;
  }
  s.q = m.q;
  s.q_dot = m.q_dot;
  s.tau = m.tau;
  s.q_command = m.q_command;
  s.q_dot_command = m.q_dot_command;
  s.p_WCogPlanned = m.p_WCogPlanned;
  s.p_WCogActual = m.p_WCogActual;
  s.p_WZmpRef = m.p_WZmpRef;
  s.p_WZmpModel = m.p_WZmpModel;
  s.p_WZmpMeasured = m.p_WZmpMeasured;
  s.zmp_measured_valid = m.zmp_measured_valid;
  return s;
}

bool endsWalk(WalkStatus s) {
  return s == WalkStatus::completed || s == WalkStatus::aborted || s == WalkStatus::fell || s == WalkStatus::failed;
}

WalkEnd walkEnd(WalkStatus s) {
  switch (s) {
    case WalkStatus::completed: return WalkEnd::completed;
    case WalkStatus::aborted: return WalkEnd::aborted;
    case WalkStatus::fell: return WalkEnd::fell;
    default: return WalkEnd::failed;
  }
}

std::string requestName(const ws::Request& r) {
  if (const auto* c = std::get_if<ws::CommandRequest>(&r)) return std::string("command ") + ws::command::name(c->command);
  return ws::requestKindName(ws::kindOf(r));
}

}  // namespace

struct Client::Impl {
  explicit Impl(const Options& o) : options(o), client(serverOptions(o)) {}

  static ws::ClientOptions serverOptions(const Options& o) {
    ws::ClientOptions c;
    c.robot = o.robot;
    c.domain_id = o.domain_id;
    c.dds_config = o.dds_config;
    c.security_dir = o.security_dir;
    c.client_id = o.client_id;
    return c;
  }

  Options options;
  ws::Client client;
  std::function<void(const State&)> on_state;
  std::function<void(const Alarm&)> on_alarm;
  std::function<void(const WalkEvent&)> on_walk;
  std::function<void(const StepEvent&)> on_step;
  std::vector<Alarm> alarms;
  std::string control_holder;
  // The walk followed by waitForWalk: the first plan id it may carry (plan ids only grow), and
  // how it ended once it did.
  std::uint64_t max_plan_id_seen = 0;
  std::uint64_t walk_min_plan_id = 0;
  std::optional<WalkEvent> walk_end;

  void send(ws::Request request) {
    const std::string what = requestName(request);
    if (!client.canSend())
      throw Error("the " + what + " request cannot be sent: security identity " + options.security_dir +
                  " has role observer (its permissions allow no request topic)");
    const auto reply = client.request(std::move(request), options.reply_timeout_s);
    if (!reply)
      throw Timeout("no reply to the " + what + " request from robot '" + options.robot + "' within " +
                    std::to_string(options.reply_timeout_s) + " s");
    control_holder = reply->control_holder;
    if (!reply->accepted) throw RequestRejected(what, reply->reason);
    // The state samples delivered before the reply may predate the request (a reset, a load):
    // state() and the state callback see only samples that arrive after it.
    client.latestState(0.0);
  }

  // A request that starts a new walk: the walk waited for is the one with a plan id above every
  // plan seen until now (events already in flight are taken first).
  void sendWalk(ws::Request request) {
    poll();
    const std::uint64_t min_id = max_plan_id_seen + 1;
    send(std::move(request));
    walk_min_plan_id = min_id;
    walk_end.reset();
  }

  void command(std::uint8_t c) { send(ws::CommandRequest{{}, c}); }

  int poll() {
    int n = 0;
    for (const auto& a : client.takeAlarms()) {
      alarms.push_back({a.t_s, alarmKind(a.kind), a.source, a.message});
      if (on_alarm) on_alarm(alarms.back());
      ++n;
    }
    for (const auto& f : client.takeFootstepStatus()) {
      const StepEvent e{f.t_s, f.plan_id, f.step_index, f.status == ws::footstep_status::kCompleted, side(f.side),
                        f.desired.p, f.actual.p};
      if (on_step) on_step(e);
      ++n;
    }
    for (const auto& w : client.takeWalkingStatus()) {
      const WalkEvent e{w.t_s, w.plan_id, walkStatus(w.status), w.steps_completed, w.steps_total, w.replan_latency_s,
                        w.detail, w.zmp_error_mean_m, w.zmp_error_max_m};
      max_plan_id_seen = std::max(max_plan_id_seen, e.plan_id);
      // A fall ends any walk; the other ends only the walk requested last (or a later re-plan of it).
      if (!walk_end && endsWalk(e.status) && (e.status == WalkStatus::fell || e.plan_id >= walk_min_plan_id))
        walk_end = e;
      if (on_walk) on_walk(e);
      ++n;
    }
    if (on_state) {
      if (auto s = client.latestState(0.0)) {
        on_state(toState(*s));
        ++n;
      }
    }
    return n;
  }
};

Client::Client(const Options& options) {
  try {
    impl_ = std::make_unique<Impl>(options);
  } catch (const std::exception& e) {
    throw Error(e.what());
  }
  if (!impl_->client.waitForServer(options.connect_timeout_s))
    throw Timeout("no walk-server for robot '" + options.robot + "' on DDS domain " + std::to_string(options.domain_id) +
                  " answered within " + std::to_string(options.connect_timeout_s) + " s");
}

Client::~Client() = default;
Client::Client(Client&&) noexcept = default;
Client& Client::operator=(Client&&) noexcept = default;

const Options& Client::options() const { return impl_->options; }

void Client::loadScenario(const std::string& name) {
  ws::LoadScenarioRequest r;
  r.name = name;
  impl_->send(r);
}

void Client::loadScenarioYaml(const std::string& yaml) {
  ws::LoadScenarioRequest r;
  r.yaml = yaml;
  impl_->send(r);
}

void Client::resetScenario() {
  ws::LoadScenarioRequest r;
  r.reset = true;
  impl_->send(r);
}

ScenarioInfo Client::scenario(double timeout_s) {
  const auto info = impl_->client.scenario(timeout_s);
  if (!info) throw Timeout("no scenario published by robot '" + impl_->options.robot + "' within " + std::to_string(timeout_s) + " s");
  return {info->name, info->model, info->yaml, info->revision};
}

Plan Client::plan(double timeout_s) {
  const auto p = impl_->client.plan(timeout_s);
  if (!p) throw Timeout("no plan published by robot '" + impl_->options.robot + "' within " + std::to_string(timeout_s) + " s");
  Plan out;
  out.t_s = p->t_s;
  out.plan_id = p->plan_id;
  out.revision = p->revision;
  out.kind = p->kind <= ws::plan_kind::kNone ? static_cast<PlanKind>(p->kind) : PlanKind::unknown;
  out.replanned = p->replanned;
  out.start_s = p->start_s;
  out.end_s = p->end_s;
  for (const auto& f : p->footsteps)
    out.steps.push_back({side(f.side), f.X_WSole.p, f.X_WSole.R, f.lift_off_s, f.touch_down_s, f.transfer_end_s});
  return out;
}

void Client::run() { impl_->sendWalk(ws::CommandRequest{{}, ws::command::kRun}); }

void Client::route(const std::vector<Waypoint>& waypoints, const RouteOptions& options) {
  ws::RouteRequest r;
  for (const Waypoint& w : waypoints) r.waypoints.push_back({w.x_m, w.y_m, w.yaw_rad});
  r.execution_mode = options.queue ? ws::execution_mode::kQueue : ws::execution_mode::kOverride;
  r.step_length_m = options.step_length_m;
  impl_->sendWalk(r);
}

void Client::footsteps(const std::vector<Footstep>& steps, const FootstepOptions& options) {
  ws::FootstepRequest r;
  r.execution_mode = options.queue ? ws::execution_mode::kQueue : ws::execution_mode::kOverride;
  r.default_swing_time_s = options.default_swing_time_s;
  r.default_transfer_time_s = options.default_transfer_time_s;
  r.final_transfer_time_s = options.final_transfer_time_s;
  for (const Footstep& s : steps) {
    ws::Footstep f;
    f.side = s.side == Side::right ? ws::robot_side::kRight : ws::robot_side::kLeft;
    f.p_WSole = s.p_WSole;
    f.quat_WSole_xyzw = {0, 0, std::sin(0.5 * s.yaw_rad), std::cos(0.5 * s.yaw_rad)};
    f.swing_height_m = s.swing_height_m;
    f.swing_time_s = s.swing_time_s;
    f.transfer_time_s = s.transfer_time_s;
    f.has_cog_height = s.cog_height_m.has_value();
    f.cog_height_m = s.cog_height_m.value_or(0.0);
    r.steps.push_back(f);
  }
  impl_->sendWalk(r);
}

void Client::addBox(const Box& box) {
  ws::TerrainEditRequest r;
  r.action = ws::terrain_action::kAdd;
  r.object_id = box.id;
  r.object_type = box.overhead ? ws::terrain_type::kOverhead : ws::terrain_type::kBox;
  r.center_m = box.center_m;
  r.size_m = box.size_m;
  r.yaw_rad = box.yaw_rad;
  impl_->send(r);
}

void Client::moveObject(const std::string& id, const Eigen::Vector3d& delta_m, double delta_yaw_rad) {
  ws::TerrainEditRequest r;
  r.action = ws::terrain_action::kMove;
  r.object_id = id;
  r.delta_m = delta_m;
  r.delta_yaw_rad = delta_yaw_rad;
  impl_->send(r);
}

void Client::removeObject(const std::string& id) {
  ws::TerrainEditRequest r;
  r.action = ws::terrain_action::kRemove;
  r.object_id = id;
  impl_->send(r);
}

void Client::pause() { impl_->command(ws::command::kPause); }
void Client::resume() { impl_->command(ws::command::kResume); }
void Client::abort() { impl_->command(ws::command::kAbort); }
void Client::takeControl() { impl_->command(ws::command::kTakeControl); }
void Client::releaseControl() { impl_->command(ws::command::kReleaseControl); }

WalkResult Client::waitForWalk(double timeout_s) {
  const double end = nowSeconds() + timeout_s;
  for (;;) {
    impl_->poll();
    if (impl_->walk_end) return {walkEnd(impl_->walk_end->status), *impl_->walk_end};
    if (nowSeconds() >= end) return {WalkEnd::timed_out, {}};
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

State Client::state(double timeout_s) {
  impl_->poll();
  const auto s = impl_->client.latestState(timeout_s);
  if (!s) throw Timeout("no state from robot '" + impl_->options.robot + "' within " + std::to_string(timeout_s) + " s");
  State out = toState(*s);
  if (impl_->on_state) impl_->on_state(out);
  return out;
}

void Client::onState(std::function<void(const State&)> callback) { impl_->on_state = std::move(callback); }
void Client::onAlarm(std::function<void(const Alarm&)> callback) { impl_->on_alarm = std::move(callback); }
void Client::onWalkEvent(std::function<void(const WalkEvent&)> callback) { impl_->on_walk = std::move(callback); }
void Client::onStepEvent(std::function<void(const StepEvent&)> callback) { impl_->on_step = std::move(callback); }

int Client::poll() { return impl_->poll(); }

void Client::spinFor(double seconds) {
  const double end = nowSeconds() + seconds;
  while (nowSeconds() < end) {
    impl_->poll();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

const std::vector<Alarm>& Client::alarms() const { return impl_->alarms; }
const std::string& Client::controlHolder() const { return impl_->control_holder; }

}  // namespace walk::client
