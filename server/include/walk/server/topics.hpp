#pragma once
// Topic names and QoS of the DDS interface (docs/DDS.md). Topics are rt/<robot>/<name> (ROS 2's
// mapping of /<robot>/<name>); the robot name is the namespace of one server.
#include <dds/dds.h>

#include <string>

namespace walk::server::topics {

inline constexpr const char* kScenarioRequest = "request/scenario";
inline constexpr const char* kRouteRequest = "request/route";
inline constexpr const char* kFootstepRequest = "request/footsteps";
inline constexpr const char* kTerrainRequest = "request/terrain";
inline constexpr const char* kCommandRequest = "request/command";
inline constexpr const char* kReply = "reply";
inline constexpr const char* kFootstepStatus = "status/footstep";
inline constexpr const char* kWalkingStatus = "status/walking";
inline constexpr const char* kScenario = "scenario";
inline constexpr const char* kState = "state";
inline constexpr const char* kAlarm = "alarm";
inline constexpr const char* kPlan = "plan";

inline std::string name(const std::string& robot, const char* topic) { return "rt/" + robot + "/" + topic; }

// The liveliness lease of every server writer (automatic): a client sees the server's writers
// "not alive" at most this long after the server stops (docs/DDS.md, "Liveliness").
inline constexpr double kServerLease_s = 0.5;
// The history depth of the reply writer: a reader that stops acknowledging (a killed client) holds
// at most this many replies unacknowledged; older ones are dropped for it, never waited for.
inline constexpr int kReplyWriterDepth = 32768;

// Each returns a new dds_qos_t (dds_delete_qos after use). Readers (clients) use these; the
// server's writers use the *WriterQos variants: the same reliability, durability and depth
// (keep last instead of keep all for replies) plus automatic liveliness with kServerLease_s and
// a max blocking time of 10 ms.
dds_qos_t* requestQos();  // reliable, keep all, volatile; writers: automatic liveliness, 1 s lease
// The server's request readers: reliable, keep all, volatile and no liveliness requirement, so that
// a writer with ROS 2's default QoS (reliable, keep last 10, volatile, automatic liveliness with an
// infinite lease) matches. The server still sees a writer's liveliness lapse after the lease the
// writer offers (1 s for this project's clients: requestQos) and releases its control then.
dds_qos_t* requestReaderQos();
dds_qos_t* replyQos();    // reliable, keep all, volatile
dds_qos_t* statusQos();   // reliable, keep last 64, volatile
dds_qos_t* stateQos();    // best effort, keep last 1, volatile
dds_qos_t* scenarioQos(); // reliable, transient local, keep last 1 (late joiners get the current scenario)
dds_qos_t* alarmQos();    // reliable, transient local, keep last 64
dds_qos_t* planQos();     // reliable, transient local, keep last 1 (late joiners get the plan walked now)

dds_qos_t* replyWriterQos();     // reliable, keep last kReplyWriterDepth, volatile
dds_qos_t* statusWriterQos();    // statusQos + lease
dds_qos_t* stateWriterQos();     // stateQos + lease
dds_qos_t* scenarioWriterQos();  // scenarioQos + lease
dds_qos_t* alarmWriterQos();     // alarmQos + lease
dds_qos_t* planWriterQos();      // planQos + lease

}  // namespace walk::server::topics
