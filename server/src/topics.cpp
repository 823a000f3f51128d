#include "walk/server/topics.hpp"

namespace walk::server::topics {
namespace {

// One topic's QoS (docs/DDS.md, "QoS per topic"): reliable with a 1 s max blocking time or best
// effort, history kind and depth, durability.
dds_qos_t* makeQos(bool reliable, dds_history_kind_t history, int32_t depth, dds_durability_kind_t durability) {
  dds_qos_t* q = dds_create_qos();
  if (reliable)
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  else
    dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
  dds_qset_history(q, history, depth);
  dds_qset_durability(q, durability);
  return q;
}

// A server writer: never waits long for a reader (a dead reader's unacknowledged samples fall out
// of the keep-last history), and announces its liveliness with a short lease.
dds_qos_t* serverWriter(dds_qos_t* q) {
  dds_reliability_kind_t kind{};
  dds_duration_t blocking = 0;
  if (dds_qget_reliability(q, &kind, &blocking) && kind == DDS_RELIABILITY_RELIABLE)
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(10));
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, static_cast<dds_duration_t>(kServerLease_s * 1e9));
  return q;
}

}  // namespace

dds_qos_t* requestQos() {
  dds_qos_t* q = makeQos(true, DDS_HISTORY_KEEP_ALL, 0, DDS_DURABILITY_VOLATILE);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(1));  // the commanding client's lease
  return q;
}

dds_qos_t* requestReaderQos() { return makeQos(true, DDS_HISTORY_KEEP_ALL, 0, DDS_DURABILITY_VOLATILE); }

dds_qos_t* replyQos() { return makeQos(true, DDS_HISTORY_KEEP_ALL, 0, DDS_DURABILITY_VOLATILE); }
dds_qos_t* statusQos() { return makeQos(true, DDS_HISTORY_KEEP_LAST, 64, DDS_DURABILITY_VOLATILE); }
dds_qos_t* stateQos() { return makeQos(false, DDS_HISTORY_KEEP_LAST, 1, DDS_DURABILITY_VOLATILE); }
dds_qos_t* scenarioQos() { return makeQos(true, DDS_HISTORY_KEEP_LAST, 1, DDS_DURABILITY_TRANSIENT_LOCAL); }
dds_qos_t* alarmQos() { return makeQos(true, DDS_HISTORY_KEEP_LAST, 64, DDS_DURABILITY_TRANSIENT_LOCAL); }
dds_qos_t* planQos() { return makeQos(true, DDS_HISTORY_KEEP_LAST, 1, DDS_DURABILITY_TRANSIENT_LOCAL); }

dds_qos_t* replyWriterQos() {
  return serverWriter(makeQos(true, DDS_HISTORY_KEEP_LAST, kReplyWriterDepth, DDS_DURABILITY_VOLATILE));
}
dds_qos_t* statusWriterQos() { return serverWriter(statusQos()); }
dds_qos_t* stateWriterQos() { return serverWriter(stateQos()); }
dds_qos_t* scenarioWriterQos() { return serverWriter(scenarioQos()); }
dds_qos_t* alarmWriterQos() { return serverWriter(alarmQos()); }
dds_qos_t* planWriterQos() { return serverWriter(planQos()); }

}  // namespace walk::server::topics
