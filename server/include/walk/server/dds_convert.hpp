#pragma once
// Conversions between the generated DDS types (walk_msgs.h) and the C++ values of requests.hpp /
// events.hpp, and writers for them. Reading a sample copies it into C++ values (strings may be
// null in a sample and read as ""); writing builds the C sample around the C++ value's storage.
#include <dds/dds.h>

#include <string>

#include "walk/server/events.hpp"
#include "walk/server/requests.hpp"
#include "walk_msgs.h"

namespace walk::server {

LoadScenarioRequest fromDds(const walk_msg_dds__LoadScenario_& m);
RouteRequest fromDds(const walk_msg_dds__Route_& m);
FootstepRequest fromDds(const walk_msg_dds__FootstepDataList_& m);
TerrainEditRequest fromDds(const walk_msg_dds__TerrainEdit_& m);
CommandRequest fromDds(const walk_msg_dds__Command_& m);

// dds_write of the request (returns its result).
dds_return_t writeRequest(dds_entity_t writer, const LoadScenarioRequest& r);
dds_return_t writeRequest(dds_entity_t writer, const RouteRequest& r);
dds_return_t writeRequest(dds_entity_t writer, const FootstepRequest& r);
dds_return_t writeRequest(dds_entity_t writer, const TerrainEditRequest& r);
dds_return_t writeRequest(dds_entity_t writer, const CommandRequest& r);

struct Reply {
  std::string client_id;
  std::uint64_t seq = 0;
  RequestKind kind = RequestKind::command;
  bool accepted = false;
  std::string reason;
  double server_time_s = 0.0;
  std::string control_holder;  // DDS Security: the identity holding control ("" when free / without security)
};
Reply fromDds(const walk_msg_dds__Reply_& m);

// Server side: an event (reply, footstep, walking, alarm) on its writer.
dds_return_t writeReply(dds_entity_t writer, const Event& e, const char* control_holder = "");
dds_return_t writeFootstepStatus(dds_entity_t writer, const Event& e);
dds_return_t writeWalkingStatus(dds_entity_t writer, const Event& e);
dds_return_t writeAlarm(dds_entity_t writer, const Event& e);
dds_return_t writeScenario(dds_entity_t writer, const ScenarioInfo& info);  // with its terrain
// Client side: the scenario with its terrain (throws walk::terrain::TerrainError for an object the
// terrain refuses, naming it).
ScenarioInfo fromDds(const walk_msg_dds__ScenarioInfo_& m);
dds_return_t writePlan(dds_entity_t writer, const PlanInfo& plan);
PlanInfo fromDds(const walk_msg_dds__FootstepPlan_& m);
// The state sample; `scratch` is a sample whose sequences are reused between calls.
dds_return_t writeState(dds_entity_t writer, const StateSample& s, walk_msg_dds__RobotState_& scratch);

void toDds(const Pose& X, walk_msg_dds__Pose_& out);
Pose fromDds(const walk_msg_dds__Pose_& m);

}  // namespace walk::server
