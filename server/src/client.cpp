#include "walk/server/client.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <random>
#include <chrono>
#include <stdexcept>
#include <thread>

#include "walk/server/dds_domain.hpp"
#include "walk/server/dds_security.hpp"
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
  if (options_.first_seq != 0) {
    next_seq_ = options_.first_seq;
  } else {
    std::random_device rd;
    next_seq_ = ((std::uint64_t{rd()} << 32 | rd()) & ((std::uint64_t{1} << 62) - 1)) + 1;
  }
  std::string certificate;
  if (!options_.security_dir.empty()) {
    const SecurityIdentity id = loadSecurityIdentity(options_.security_dir);
    if (id.role == "server")
      throw std::runtime_error("security identity '" + id.dir + "' has role server: a client needs a commander or observer identity");
    role_ = id.role;
    certificate = id.certificate_pem;
    ensureDomain(options_.domain_id, composeDdsConfig(options_.dds_config, &id));
  } else {
    ensureDomain(options_.domain_id, options_.dds_config);
  }
  participant_ = dds_create_participant(options_.domain_id, nullptr, nullptr);
  check(participant_, options_.security_dir.empty()
                          ? std::string("create participant")
                          : "create participant with DDS Security identity " + options_.security_dir +
                                " (refused: Cyclone's log says which file: expired or revoked certificate, another CA, a "
                                "permissions or governance file that fails its signature)");
  const std::string& robot = options_.robot;
  auto topic = [&](const dds_topic_descriptor_t* desc, const char* name) {
    const dds_entity_t t = dds_create_topic(participant_, desc, topics::name(robot, name).c_str(), nullptr, nullptr);
    check(t, std::string("create topic ") + name);
    return t;
  };
  if (role_ != "observer") {
    dds_qos_t* q = topics::requestQos();
    // Secured: the certificate this participant authenticated with, so that the server can name
    // the identity (identity_check.hpp; only accepted when it gives this participant's GUID).
    if (!certificate.empty()) {
      const std::string ud = kIdentityUserDataPrefix + certificate;
      dds_qset_userdata(q, ud.data(), ud.size());
    }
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
  if (role_ != "observer") r_reply_ = reader(&walk_msg_dds__Reply__desc, topics::kReply, topics::replyQos());
  r_footstep_ = reader(&walk_msg_dds__FootstepStatus__desc, topics::kFootstepStatus, topics::statusQos());
  r_walking_ = reader(&walk_msg_dds__WalkingStatus__desc, topics::kWalkingStatus, topics::statusQos());
  r_state_ = reader(&walk_msg_dds__RobotState__desc, topics::kState, topics::stateQos());
  r_scenario_ = reader(&walk_msg_dds__ScenarioInfo__desc, topics::kScenario, topics::scenarioQos());
  r_alarm_ = reader(&walk_msg_dds__Alarm__desc, topics::kAlarm, topics::alarmQos());
  r_plan_ = reader(&walk_msg_dds__FootstepPlan__desc, topics::kPlan, topics::planQos());
  reply_ws_ = dds_create_waitset(participant_);
  check(reply_ws_, "create waitset");
  if (r_reply_ != 0) {
    const dds_entity_t rc = dds_create_readcondition(r_reply_, DDS_ANY_STATE);
    check(rc, "create read condition");
    check(dds_waitset_attach(reply_ws_, rc, 0), "attach read condition");
  }
}

Client::~Client() {
  if (participant_ > 0) dds_delete(participant_);
}

bool Client::waitForServer(double timeout_s) {
  const double end = now_s() + timeout_s;
  if (!canSend()) {
    // An observer: the server is the participant writing the state (under security only the server
    // identity may write it).
    for (;;) {
      dds_instance_handle_t pubs[16];
      const dds_return_t np = dds_get_matched_publications(r_state_, pubs, 16);
      if (server_participant_ != 0) {
        bool pinned = false;
        for (dds_return_t j = 0; j < std::min<dds_return_t>(np, 16); ++j)
          pinned = pinned || participantOf(r_state_, pubs[j]) == server_participant_;
        if (pinned) return true;
        server_participant_ = 0;
      }
      if (np > 0) {
        server_participant_ = participantOf(r_state_, pubs[0]);
        server_alive_ = server_seen_alive_ = false;
        if (server_participant_ != 0) return true;
      }
      if (now_s() > end) return false;
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
  }
  for (;;) {
    bool all = true;
    for (dds_entity_t w : w_) {
      dds_publication_matched_status_t s{};
      dds_get_publication_matched_status(w, &s);
      all = all && s.current_count > 0;
    }
    dds_subscription_matched_status_t r{};
    dds_get_subscription_matched_status(r_reply_, &r);
    if (all && r.current_count > 0) {
      // The server: a participant with a reader on the command topic and a writer on the reply topic.
      dds_instance_handle_t subs[16], pubs[16];
      const dds_return_t ns = dds_get_matched_subscriptions(w_[static_cast<int>(RequestKind::command)], subs, 16);
      const dds_return_t np = dds_get_matched_publications(r_reply_, pubs, 16);
      // A pinned server that is no longer matched (it stopped) gives way to the one matched now.
      bool pinned_matched = false;
      for (dds_return_t j = 0; j < std::min<dds_return_t>(np, 16); ++j)
        pinned_matched = pinned_matched || (server_participant_ != 0 && participantOf(r_reply_, pubs[j]) == server_participant_);
      if (!pinned_matched) server_participant_ = 0;
      for (dds_return_t i = 0; i < std::min<dds_return_t>(ns, 16) && server_participant_ == 0; ++i) {
        std::uint64_t p = 0;
        if (dds_builtintopic_endpoint_t* ep =
                dds_get_matched_subscription_data(w_[static_cast<int>(RequestKind::command)], subs[i])) {
          p = participantId(ep->participant_key);
          dds_builtintopic_free_endpoint(ep);
        }
        for (dds_return_t j = 0; j < std::min<dds_return_t>(np, 16) && p != 0; ++j)
          if (participantOf(r_reply_, pubs[j]) == p) {
            server_participant_ = p;
            server_alive_ = server_seen_alive_ = false;
            break;
          }
      }
      if (server_participant_ != 0) return true;
    }
    if (now_s() > end) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::uint64_t Client::participantOf(dds_entity_t reader, std::uint64_t publication) {
  auto it = participant_of_.find(publication);
  if (it != participant_of_.end()) return it->second;
  std::uint64_t p = 0;
  if (dds_builtintopic_endpoint_t* ep = dds_get_matched_publication_data(reader, publication)) {
    p = participantId(ep->participant_key);
    dds_builtintopic_free_endpoint(ep);
  }
  if (p != 0) participant_of_.emplace(publication, p);
  return p;
}

std::uint64_t Client::participantId(const dds_guid_t& guid) {
  const std::string key(reinterpret_cast<const char*>(guid.v), sizeof guid.v);
  return participant_ids_.try_emplace(key, participant_ids_.size() + 1).first->second;
}

bool Client::fromServer(dds_entity_t reader, std::uint64_t publication) {
  if (server_participant_ == 0) waitForServer(0.0);
  const bool ok = server_participant_ != 0 && participantOf(reader, publication) == server_participant_;
  if (!ok) ++foreign_ignored_;
  return ok;
}

bool Client::serverAlive() {
  if (server_participant_ == 0) return false;
  // The liveliness changes of the state writers: only the pinned server's count (another
  // participant's writer on the topic keeps nothing alive).
  dds_liveliness_changed_status_t l{};
  dds_get_liveliness_changed_status(r_state_, &l);
  if (l.last_publication_handle != 0 && participantOf(r_state_, l.last_publication_handle) == server_participant_) {
    if (l.not_alive_count_change > 0 || l.alive_count_change < 0) server_alive_ = false;
    else if (l.alive_count_change > 0) server_alive_ = true;
  }
  if (l.alive_count == 0) server_alive_ = false;
  else if (!server_alive_ && l.alive_count_change == 0 && l.not_alive_count_change == 0) {
    // No change reported since the last call: alive when the server's state writer is matched
    // and some writer is alive (the first call after the match).
    dds_instance_handle_t pubs[16];
    const dds_return_t n = dds_get_matched_publications(r_state_, pubs, 16);
    for (dds_return_t i = 0; i < std::min<dds_return_t>(n, 16) && !server_seen_alive_; ++i)
      if (participantOf(r_state_, pubs[i]) == server_participant_) server_alive_ = true;
  }
  server_seen_alive_ = server_seen_alive_ || server_alive_;
  return server_alive_;
}

std::uint64_t Client::send(Request& request) {
  if (!canSend())
    throw std::runtime_error("this client's security identity (" + options_.security_dir + ", role " + role_ +
                             ") may not send requests: its permissions allow no request topic");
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
  if (r_reply_ == 0) return 0;
  takeAll<walk_msg_dds__Reply_>(r_reply_, [&](const walk_msg_dds__Reply_& m, const dds_sample_info_t& info) {
    if (m.client_id == nullptr || options_.client_id != m.client_id) return;
    if (!fromServer(r_reply_, info.publication_handle)) return;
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
  takeAll<walk_msg_dds__WalkingStatus_>(r_walking_, [&](const walk_msg_dds__WalkingStatus_& m, const dds_sample_info_t& info) {
    if (!fromServer(r_walking_, info.publication_handle)) return;
    out.push_back({m.time, m.plan_id, m.status, m.steps_completed, m.steps_total, m.replan_latency, str(m.detail),
                   m.zmp_error_mean, m.zmp_error_max, m.zmp_error_samples});
  });
  return out;
}

std::vector<FootstepStatusMsg> Client::takeFootstepStatus() {
  std::vector<FootstepStatusMsg> out;
  takeAll<walk_msg_dds__FootstepStatus_>(r_footstep_, [&](const walk_msg_dds__FootstepStatus_& m, const dds_sample_info_t& info) {
    if (!fromServer(r_footstep_, info.publication_handle)) return;
    out.push_back({m.time, m.plan_id, m.step_index, m.status, m.robot_side, fromDds(m.desired), fromDds(m.actual)});
  });
  return out;
}

std::vector<AlarmMsg> Client::takeAlarms() {
  std::vector<AlarmMsg> out;
  takeAll<walk_msg_dds__Alarm_>(r_alarm_, [&](const walk_msg_dds__Alarm_& m, const dds_sample_info_t& info) {
    if (!fromServer(r_alarm_, info.publication_handle)) return;
    out.push_back({m.time, m.kind, str(m.source), str(m.message)});
  });
  return out;
}

std::optional<StateMsg> Client::latestState(double timeout_s) {
  const double end = now_s() + timeout_s;
  for (;;) {
    std::optional<StateMsg> out;
    takeAll<walk_msg_dds__RobotState_>(r_state_, [&](const walk_msg_dds__RobotState_& m, const dds_sample_info_t& info) {
      if (!fromServer(r_state_, info.publication_handle)) return;
      ++states_received_;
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
      s.q_command.assign(m.q_command._buffer, m.q_command._buffer + m.q_command._length);
      s.q_dot_command.assign(m.q_dot_command._buffer, m.q_dot_command._buffer + m.q_dot_command._length);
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
    takeAll<walk_msg_dds__ScenarioInfo_>(r_scenario_, [&](const walk_msg_dds__ScenarioInfo_& m, const dds_sample_info_t& info) {
      if (!fromServer(r_scenario_, info.publication_handle)) return;
      out = fromDds(m);
    });
    if (out) return out;
    if (now_s() > end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

std::optional<PlanInfo> Client::plan(double timeout_s) {
  const double end = now_s() + timeout_s;
  for (;;) {
    std::optional<PlanInfo> out;
    takeAll<walk_msg_dds__FootstepPlan_>(r_plan_, [&](const walk_msg_dds__FootstepPlan_& m, const dds_sample_info_t& info) {
      if (!fromServer(r_plan_, info.publication_handle)) return;
      out = fromDds(m);
    });
    if (out) return out;
    if (now_s() > end) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
}

}  // namespace walk::server
