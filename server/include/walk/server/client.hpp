#pragma once
// A client of one server (robot namespace) over DDS: sends requests with its client id and
// increasing sequence numbers, waits for their replies, and reads status, state, alarms and the
// current scenario. Used by walk-cli, the tests and the benchmarks. Not thread safe: one thread
// per Client.
#include <dds/dds.h>

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "walk/server/dds_convert.hpp"
#include "walk/server/requests.hpp"

namespace walk::server {

struct ClientOptions {
  std::string robot = "walker";
  std::uint32_t domain_id = 0;
  std::string dds_config;  // empty: the embedded loopback configuration
  // DDS Security (docs/SECURITY.md): an identity folder made by walk-security (role commander or
  // observer); empty: no security. An observer reads status, state, alarms and the scenario and
  // has no request writers (send() throws).
  std::string security_dir;
  std::string client_id;   // empty: "client-<pid>-<n>"
  // The first request's sequence number; 0: a random one below 2^62, so that another process
  // sending under the same client id cannot predict (and collide with) this client's replies.
  std::uint64_t first_seq = 0;
};

struct WalkingStatusMsg {
  double t_s = 0.0;
  std::uint64_t plan_id = 0;
  std::uint8_t status = 0;
  int steps_completed = 0, steps_total = 0;
  double replan_latency_s = 0.0;
  std::string detail;
  double zmp_error_mean_m = 0.0, zmp_error_max_m = 0.0;
  int zmp_error_samples = 0;
};

struct FootstepStatusMsg {
  double t_s = 0.0;
  std::uint64_t plan_id = 0;
  int step_index = -1;
  std::uint8_t status = 0, side = 0;
  Pose desired, actual;
};

struct AlarmMsg {
  double t_s = 0.0;
  std::uint8_t kind = 0;
  std::string source, message;
};

struct StateMsg {
  double t_s = 0.0;
  std::uint64_t cycle = 0;
  std::uint8_t mode = 0, support_phase = 0, stance_side = 0;
  int step_index = -1, steps_total = 0;
  Pose X_WPelvis;
  std::array<Pose, 2> X_WSole;  // measured sole frames (left, right)
  std::vector<double> q, q_dot, tau;
  std::vector<double> q_command, q_dot_command;  // the joint targets sent to the motors that cycle
  Eigen::Vector3d p_WCogPlanned, p_WCogActual, p_WZmpRef, p_WZmpModel, p_WZmpMeasured;
  bool zmp_measured_valid = false;
};

class Client {
 public:
  explicit Client(const ClientOptions& options);
  ~Client();
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  const std::string& clientId() const { return options_.client_id; }
  // The role of the security identity ("" without security).
  const std::string& securityRole() const { return role_; }
  bool canSend() const { return w_[0] != 0; }
  // True once the server's request readers and reply writer are matched. Pins the server: the
  // participant that has the request readers and writes the replies (docs/DDS.md, "Who is the
  // server"); samples on the reply, status, state, scenario and alarm topics from any other
  // participant are ignored (counted in foreignSamplesIgnored()).
  bool waitForServer(double timeout_s);
  std::uint64_t serverParticipant() const { return server_participant_; }
  std::uint64_t foreignSamplesIgnored() const { return foreign_ignored_; }
  // Liveliness of the server's writers (automatic, lease topics::kServerLease_s): true while the
  // pinned server's state writer is alive. After a server is killed it turns false within the
  // lease plus the reader's lease check.
  bool serverAlive();

  // Sends the request with this client's id and the next sequence number (written into the
  // request's header); returns the sequence number, 0 when the write failed.
  std::uint64_t send(Request& request);
  // The reply to `seq`, std::nullopt on timeout.
  std::optional<Reply> waitReply(std::uint64_t seq, double timeout_s);
  // send + waitReply.
  std::optional<Reply> request(Request request, double timeout_s);
  // Replies received so far for this client (taken from DDS), by sequence number.
  std::size_t pollReplies();
  std::size_t repliesReceived() const { return replies_received_; }

  std::vector<WalkingStatusMsg> takeWalkingStatus();
  std::vector<FootstepStatusMsg> takeFootstepStatus();
  std::vector<AlarmMsg> takeAlarms();
  // The newest state sample within timeout_s.
  std::optional<StateMsg> latestState(double timeout_s);
  std::size_t statesReceived() const { return states_received_; }  // state samples taken so far
  // The newest scenario (with the server's current terrain) within timeout_s. Throws
  // walk::terrain::TerrainError when the server's terrain has an object this side refuses.
  std::optional<ScenarioInfo> scenario(double timeout_s);
  // The newest footstep plan (topic plan: published when a walk starts, is re-planned or stopped,
  // and at a scenario load or reset) within timeout_s; std::nullopt when none came.
  std::optional<PlanInfo> plan(double timeout_s);

  // The DDS writer of a request kind (tests: deleting a client releases control).
  dds_entity_t participant() const { return participant_; }

 private:
  ClientOptions options_;
  std::string role_;
  dds_entity_t participant_ = 0;
  dds_entity_t w_[5] = {};  // by RequestKind
  dds_entity_t r_reply_ = 0, r_footstep_ = 0, r_walking_ = 0, r_state_ = 0, r_scenario_ = 0, r_alarm_ = 0, r_plan_ = 0;
  dds_entity_t reply_ws_ = 0;
  bool fromServer(dds_entity_t reader, std::uint64_t publication);
  std::uint64_t participantOf(dds_entity_t reader, std::uint64_t publication);
  std::uint64_t server_participant_ = 0;
  std::uint64_t foreign_ignored_ = 0;
  bool server_alive_ = false, server_seen_alive_ = false;
  std::map<std::uint64_t, std::uint64_t> participant_of_;  // writer -> participant id
  std::map<std::string, std::uint64_t> participant_ids_;   // participant GUID -> id (1, 2, ...)
  std::uint64_t participantId(const dds_guid_t& guid);
  std::uint64_t next_seq_ = 1;
  std::map<std::uint64_t, Reply> replies_;
  std::size_t replies_received_ = 0, states_received_ = 0;
};

}  // namespace walk::server
