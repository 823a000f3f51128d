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

}  // namespace

dds_qos_t* requestQos() {
  dds_qos_t* q = makeQos(true, DDS_HISTORY_KEEP_ALL, 0, DDS_DURABILITY_VOLATILE);
  dds_qset_liveliness(q, DDS_LIVELINESS_AUTOMATIC, DDS_SECS(1));  // the commanding client's lease
  return q;
}

dds_qos_t* replyQos() { return makeQos(true, DDS_HISTORY_KEEP_ALL, 0, DDS_DURABILITY_VOLATILE); }
dds_qos_t* statusQos() { return makeQos(true, DDS_HISTORY_KEEP_LAST, 64, DDS_DURABILITY_VOLATILE); }
dds_qos_t* stateQos() { return makeQos(false, DDS_HISTORY_KEEP_LAST, 1, DDS_DURABILITY_VOLATILE); }
dds_qos_t* scenarioQos() { return makeQos(true, DDS_HISTORY_KEEP_LAST, 1, DDS_DURABILITY_TRANSIENT_LOCAL); }
dds_qos_t* alarmQos() { return makeQos(true, DDS_HISTORY_KEEP_LAST, 64, DDS_DURABILITY_TRANSIENT_LOCAL); }

}  // namespace walk::server::topics
