#include "walk/server/client.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "walk/server/dds_domain.hpp"
#include "walk/server/dds_take.hpp"
#include "walk/server/topics.hpp"

namespace walk::server {
namespace {

void check(dds_entity_t e, const std::string& what) {
  if (e < 0) throw std::runtime_error("DDS: " + what + " failed: " + dds_strretcode(e));
}

std::string str(const char* s) { return s ? std::string(s) : std::string(); }

Eigen::Vector3d vec3(const double* v) { return {v[0], v[1], v[2]}; }

double now_s() { return monotonicSeconds(); }

}  // namespace

Client::Client(const ClientOptions& options) : options_(options) {
  static std::atomic<int> counter{0};
  if (options_.client_id.empty())
    options_.client_id = "client-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
  if (!validRobotName(options_.robot))
    throw std::runtime_error("robot name '" + options_.robot + "' is not a ROS 2 name token");
  ensureDomain(options_.domain_id, options_.dds_config);
  participant_ = dds_create_participant(options_.domain_id, nullptr, nullptr);
  check(participant_, "create participant");
  const std::string& robot = options_.robot;
  auto topic = [&](const dds_topic_descriptor_t* desc, const char* name) {
    const dds_entity_t t = dds_create_topic(participant_, desc, topics::name(robot, name).c_str(), nullptr, nullptr);
    check(t, std::string("create topic ") + name);
    return t;
  };
  {
    dds_qos_t* q = topics::requestQos();
    const std::pair<const dds_topic_descriptor_t*, const char*> req[5] = {
        {&walk_msg_dds__LoadScenario__desc, topics::kScenarioRequest},
        {&walk_msg_dds__Route__desc, topics::kRouteRequest},
        {&walk_msg_dds__FootstepDataList__desc, topics::kFootstepRequest},
        {&walk_msg_dds__TerrainEdit__desc, topics::kTerrainRequest},
        {&walk_msg_dds__Command__desc, topics::kCommandRequest}};
    for (int i = 0; i < 5; ++i) {
      w_[i] = dds_create_writer(participant_, topic(req[i].first, req[i].second), q, nullptr);
      check(w_[i], std::string("create writer ") + req[i].second);
    }
    dds_delete_qos(q);
  }
  auto reader = [&](const dds_topic_descriptor_t* desc, const char* name, dds_qos_t* q) {
    const dds_entity_t r = dds_create_reader(participant_, topic(desc, name), q, nullptr);
    dds_delete_qos(q);
    check(r, std::string("create reader ") + name);
    return r;
  };
  r_reply_ = reader(&walk_msg_dds__Reply__desc, topics::kReply, topics::replyQos());
  r_footstep_ = reader(&walk_msg_dds__FootstepStatus__desc, topics::kFootstepStatus, topics::statusQos());
  r_walking_ = reader(&walk_msg_dds__WalkingStatus__desc, topics::kWalkingStatus, topics::statusQos());
  r_state_ = reader(&walk_msg_dds__RobotState__desc, topics::kState, topics::stateQos());
  r_scenario_ = reader(&walk_msg_dds__ScenarioInfo__desc, topics::kScenario, topics::scenarioQos());
  r_alarm_ = reader(&walk_msg_dds__Alarm__desc, topics::kAlarm, topics::alarmQos());
  reply_ws_ = dds_create_waitset(participant_);
  check(reply_ws_, "create waitset");
  const dds_entity_t rc = dds_create_readcondition(r_reply_, DDS_ANY_STATE);
  check(rc, "create read condition");
  check(dds_waitset_attach(reply_ws_, rc, 0), "attach read condition");
}

Client::~Client() {
  if (participant_ > 0) dds_delete(participant_);
}

bool Client::waitForServer(double timeout_s) {
  const double end = now_s() + timeout_s;
  for (;;) {
    bool all = true;
    for (dds_entity_t w : w_) {
      dds_publication_matched_status_t s{};
      dds_get_publication_matched_status(w, &s);
      all = all && s.current_count > 0;
    }
    dds_subscription_matched_status_t r{};
    dds_get_subscription_matched_status(r_reply_, &r);
    if (all && r.current_count > 0) return true;
    if (now_s() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::uint64_t Client::send(Request& request) {
  const std::uint64_t seq = next_seq_++;
  return std::visit(
      [&](auto& r) -> std::uint64_t {
        r.header.client_id = options_.client_id;
        r.header.seq = seq;
        const dds_return_t rc = writeRequest(w_[static_cast<int>(kindOf(request))], r);
        return rc == DDS_RETCODE_OK ? seq : 0;
      },
      request);
}

std::size_t Client::pollReplies() {
  std::size_t n = 0;
  takeAll<walk_msg_dds__Reply_>(r_reply_, [&](const walk_msg_dds__Reply_& m) {
    if (m.client_id == nullptr || options_.client_id != m.client_id) return;
    replies_[m.seq] = fromDds(m);
    ++replies_received_;
    ++n;
  });
  return n;
}

std::optional<Reply> Client::waitReply(std::uint64_t seq, double timeout_s) {
  const double end = now_s() + timeout_s;
  for (;;) {
    pollReplies();
    auto it = replies_.find(seq);
    if (it != replies_.end()) {
      Reply r = std::move(it->second);
      replies_.erase(it);
      return r;
    }
    const double left = end - now_s();
    if (left <= 0) return std::nullopt;
    dds_attach_t t;
    dds_waitset_wait(reply_ws_, &t, 1, DDS_USECS(static_cast<int64_t>(std::min(left, 0.05) * 1e6) + 1));
  }
}

std::optional<Reply> Client::request(Request request, double timeout_s) {
  const std::uint64_t seq = send(request);
  if (seq == 0) return std::nullopt;
  return waitReply(seq, timeout_s);
}

std::vector<WalkingStatusMsg> Client::takeWalkingStatus() {
  std::vector<WalkingStatusMsg> out;
  takeAll<walk_msg_dds__WalkingStatus_>(r_walking_, [&](const walk_msg_dds__WalkingStatus_& m) {
    out.push_back({m.time, m.plan_id, m.status, m.steps_completed, m.steps_total, m.replan_latency, str(m.detail),
                   m.zmp_error_mean, m.zmp_error_max, m.zmp_error_samples});
  });
  return out;
}

std::vector<FootstepStatusMsg> Client::takeFootstepStatus() {
  std::vector<FootstepStatusMsg> out;
  takeAll<walk_msg_dds__FootstepStatus_>(r_footstep_, [&](const walk_msg_dds__FootstepStatus_& m) {
    out.push_back({m.time, m.plan_id, m.step_index, m.status, m.robot_side, fromDds(m.desired), fromDds(m.actual)});
  });
  return out;
}

std::vector<AlarmMsg> Client::takeAlarms() {
  std::vector<AlarmMsg> out;
  takeAll<walk_msg_dds__Alarm_>(r_alarm_, [&](const walk_msg_dds__Alarm_& m) {
    out.push_back({m.time, m.kind, str(m.source), str(m.message)});
  });
  return out;
}

std::optional<StateMsg> Client::latestState(double timeout_s) {
  const double end = now_s() + timeout_s;
  for (;;) {
    std::optional<StateMsg> out;
    takeAll<walk_msg_dds__RobotState_>(r_state_, [&](const walk_msg_dds__RobotState_& m) {
      StateMsg s;
      s.t_s = m.time;
      s.cycle = m.cycle;
      s.mode = m.mode;
      s.support_phase = m.support_phase;
      s.stance_side = m.stance_side;
      s.step_index = m.step_index;
      s.steps_total = m.steps_total;
      s.X_WPelvis = fromDds(m.base);
      s.X_WSole[0] = fromDds(m.sole[0]);
      s.X_WSole[1] = fromDds(m.sole[1]);
      s.q.assign(m.q._buffer, m.q._buffer + m.q._length);
      s.q_dot.assign(m.q_dot._buffer, m.q_dot._buffer + m.q_dot._length);
      s.tau.assign(m.tau._buffer, m.tau._buffer + m.tau._length);
      s.p_WCogPlanned = vec3(m.cog_planned);
      s.p_WCogActual = vec3(m.cog_actual);
      s.p_WZmpRef = vec3(m.zmp_reference);
      s.p_WZmpModel = vec3(m.zmp_model);
      s.p_WZmpMeasured = vec3(m.zmp_measured);
      s.zmp_measured_valid = m.zmp_measured_valid;
      out = std::move(s);
    });
    if (out) return out;
    if (now_s() > end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

std::optional<ScenarioInfo> Client::scenario(double timeout_s) {
  const double end = now_s() + timeout_s;
  for (;;) {
    std::optional<ScenarioInfo> out;
    takeAll<walk_msg_dds__ScenarioInfo_>(r_scenario_, [&](const walk_msg_dds__ScenarioInfo_& m) {
      out = ScenarioInfo{str(m.name), str(m.model), str(m.yaml), m.revision};
    });
    if (out) return out;
    if (now_s() > end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace walk::server
