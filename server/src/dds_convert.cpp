#include "walk/server/dds_convert.hpp"

#include <Eigen/Geometry>
#include <vector>

namespace walk::server {
namespace {

std::string str(const char* s) { return s ? std::string(s) : std::string(); }
char* cstr(const std::string& s) { return const_cast<char*>(s.c_str()); }

RequestHeader header(const walk_msg_dds__RequestHeader_& h) { return {str(h.client_id), h.seq}; }
walk_msg_dds__RequestHeader_ header(const RequestHeader& h) { return {cstr(h.client_id), h.seq}; }

Eigen::Vector3d vec3(const double* v) { return {v[0], v[1], v[2]}; }
void put3(const Eigen::Vector3d& v, double* out) {
  for (int i = 0; i < 3; ++i) out[i] = v[i];
}

}  // namespace

void toDds(const Pose& X, walk_msg_dds__Pose_& out) {
  put3(X.p, out.position);
  const Eigen::Quaterniond q(X.R);
  out.orientation[0] = q.x();
  out.orientation[1] = q.y();
  out.orientation[2] = q.z();
  out.orientation[3] = q.w();
}

Pose fromDds(const walk_msg_dds__Pose_& m) {
  Pose X;
  X.p = vec3(m.position);
  X.R = Eigen::Quaterniond(m.orientation[3], m.orientation[0], m.orientation[1], m.orientation[2]).normalized().toRotationMatrix();
  return X;
}

LoadScenarioRequest fromDds(const walk_msg_dds__LoadScenario_& m) {
  return {header(m.header), str(m.name), str(m.yaml), m.reset};
}

RouteRequest fromDds(const walk_msg_dds__Route_& m) {
  RouteRequest r;
  r.header = header(m.header);
  r.waypoints.reserve(m.waypoints._length);
  for (uint32_t i = 0; i < m.waypoints._length; ++i)
    r.waypoints.push_back({m.waypoints._buffer[i].x, m.waypoints._buffer[i].y, m.waypoints._buffer[i].yaw});
  r.execution_mode = m.execution_mode;
  r.step_length_m = m.step_length;
  return r;
}

FootstepRequest fromDds(const walk_msg_dds__FootstepDataList_& m) {
  FootstepRequest r;
  r.header = header(m.header);
  r.steps.reserve(m.footstep_data_list._length);
  for (uint32_t i = 0; i < m.footstep_data_list._length; ++i) {
    const auto& f = m.footstep_data_list._buffer[i];
    Footstep s;
    s.side = f.robot_side;
    s.p_WSole = vec3(f.location);
    s.quat_WSole_xyzw = {f.orientation[0], f.orientation[1], f.orientation[2], f.orientation[3]};
    s.swing_height_m = f.swing_height;
    s.swing_time_s = f.swing_duration;
    s.transfer_time_s = f.transfer_duration;
    s.has_cog_height = f.has_cog_height;
    s.cog_height_m = f.cog_height;
    r.steps.push_back(s);
  }
  r.execution_mode = m.execution_mode;
  r.default_swing_time_s = m.default_swing_duration;
  r.default_transfer_time_s = m.default_transfer_duration;
  r.final_transfer_time_s = m.final_transfer_duration;
  return r;
}

TerrainEditRequest fromDds(const walk_msg_dds__TerrainEdit_& m) {
  TerrainEditRequest r;
  r.header = header(m.header);
  r.action = m.action;
  r.object_id = str(m.object_id);
  r.object_type = m.object_type;
  r.center_m = vec3(m.center);
  r.size_m = vec3(m.size);
  r.yaw_rad = m.yaw;
  r.height_start_m = m.height_start;
  r.height_end_m = m.height_end;
  r.delta_m = vec3(m.delta);
  r.delta_yaw_rad = m.delta_yaw;
  return r;
}

CommandRequest fromDds(const walk_msg_dds__Command_& m) { return {header(m.header), m.command}; }

dds_return_t writeRequest(dds_entity_t writer, const LoadScenarioRequest& r) {
  walk_msg_dds__LoadScenario_ m{header(r.header), cstr(r.name), cstr(r.yaml), r.reset};
  return dds_write(writer, &m);
}

dds_return_t writeRequest(dds_entity_t writer, const RouteRequest& r) {
  std::vector<walk_msg_dds__Waypoint_> w;
  w.reserve(r.waypoints.size());
  for (const auto& p : r.waypoints) w.push_back({p.x_m, p.y_m, p.yaw_rad});
  walk_msg_dds__Route_ m{};
  m.header = header(r.header);
  m.waypoints._length = m.waypoints._maximum = static_cast<uint32_t>(w.size());
  m.waypoints._buffer = w.data();
  m.waypoints._release = false;
  m.execution_mode = r.execution_mode;
  m.step_length = r.step_length_m;
  return dds_write(writer, &m);
}

dds_return_t writeRequest(dds_entity_t writer, const FootstepRequest& r) {
  std::vector<walk_msg_dds__FootstepData_> steps(r.steps.size());
  for (std::size_t i = 0; i < r.steps.size(); ++i) {
    const Footstep& s = r.steps[i];
    auto& f = steps[i];
    f.robot_side = s.side;
    put3(s.p_WSole, f.location);
    for (int k = 0; k < 4; ++k) f.orientation[k] = s.quat_WSole_xyzw[k];
    f.swing_height = s.swing_height_m;
    f.swing_duration = s.swing_time_s;
    f.transfer_duration = s.transfer_time_s;
    f.has_cog_height = s.has_cog_height;
    f.cog_height = s.cog_height_m;
  }
  walk_msg_dds__FootstepDataList_ m{};
  m.header = header(r.header);
  m.footstep_data_list._length = m.footstep_data_list._maximum = static_cast<uint32_t>(steps.size());
  m.footstep_data_list._buffer = steps.data();
  m.footstep_data_list._release = false;
  m.execution_mode = r.execution_mode;
  m.default_swing_duration = r.default_swing_time_s;
  m.default_transfer_duration = r.default_transfer_time_s;
  m.final_transfer_duration = r.final_transfer_time_s;
  return dds_write(writer, &m);
}

dds_return_t writeRequest(dds_entity_t writer, const TerrainEditRequest& r) {
  walk_msg_dds__TerrainEdit_ m{};
  m.header = header(r.header);
  m.action = r.action;
  m.object_id = cstr(r.object_id);
  m.object_type = r.object_type;
  put3(r.center_m, m.center);
  put3(r.size_m, m.size);
  m.yaw = r.yaw_rad;
  m.height_start = r.height_start_m;
  m.height_end = r.height_end_m;
  put3(r.delta_m, m.delta);
  m.delta_yaw = r.delta_yaw_rad;
  return dds_write(writer, &m);
}

dds_return_t writeRequest(dds_entity_t writer, const CommandRequest& r) {
  walk_msg_dds__Command_ m{header(r.header), r.command};
  return dds_write(writer, &m);
}

Reply fromDds(const walk_msg_dds__Reply_& m) {
  return {str(m.client_id), m.seq, static_cast<RequestKind>(m.request_kind), m.accepted, str(m.reason), m.server_time,
          str(m.control_holder)};
}

dds_return_t writeReply(dds_entity_t writer, const Event& e, const char* control_holder) {
  walk_msg_dds__Reply_ m{const_cast<char*>(e.client_id.c_str()), e.seq, e.request_kind, e.accepted,
                         const_cast<char*>(e.text.c_str()), e.t_s, const_cast<char*>(control_holder)};
  return dds_write(writer, &m);
}

dds_return_t writeFootstepStatus(dds_entity_t writer, const Event& e) {
  walk_msg_dds__FootstepStatus_ m{};
  m.time = e.t_s;
  m.plan_id = e.plan_id;
  m.step_index = e.step_index;
  m.status = e.status;
  m.robot_side = e.side;
  toDds(e.desired, m.desired);
  toDds(e.actual, m.actual);
  return dds_write(writer, &m);
}

dds_return_t writeWalkingStatus(dds_entity_t writer, const Event& e) {
  walk_msg_dds__WalkingStatus_ m{};
  m.time = e.t_s;
  m.plan_id = e.plan_id;
  m.status = e.status;
  m.steps_completed = e.steps_completed;
  m.steps_total = e.steps_total;
  m.replan_latency = e.replan_latency_s;
  m.detail = const_cast<char*>(e.text.c_str());
  m.zmp_error_mean = e.zmp_error_mean_m;
  m.zmp_error_max = e.zmp_error_max_m;
  m.zmp_error_samples = e.zmp_error_samples;
  return dds_write(writer, &m);
}

dds_return_t writeAlarm(dds_entity_t writer, const Event& e) {
  walk_msg_dds__Alarm_ m{e.t_s, e.alarm_kind, const_cast<char*>(e.source.c_str()), const_cast<char*>(e.text.c_str())};
  return dds_write(writer, &m);
}

dds_return_t writeScenario(dds_entity_t writer, const ScenarioInfo& info) {
  const auto& objects = info.terrain.objects();
  std::vector<walk_msg_dds__TerrainObject_> t(objects.size());
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const terrain::TerrainObject& o = objects[i];
    auto& m = t[i];
    m.id = cstr(o.id);
    m.object_type = static_cast<std::uint8_t>(o.type);
    m.center[0] = o.center_xy_m.x();
    m.center[1] = o.center_xy_m.y();
    m.yaw = o.yaw_rad;
    m.half_size[0] = o.half_size_m.x();
    m.half_size[1] = o.half_size_m.y();
    m.bottom_z = o.bottom_z_m;
    m.top_z = o.top_z_m;
    m.top_slope = o.top_slope;
    m.floating = o.floating;
  }
  walk_msg_dds__ScenarioInfo_ m{};
  m.name = cstr(info.name);
  m.model = cstr(info.model);
  m.yaml = cstr(info.yaml);
  m.revision = info.revision;
  m.ground_z = info.terrain.groundPlaneZ();
  m.terrain._length = m.terrain._maximum = static_cast<uint32_t>(t.size());
  m.terrain._buffer = t.data();
  m.terrain._release = false;
  return dds_write(writer, &m);
}

ScenarioInfo fromDds(const walk_msg_dds__ScenarioInfo_& m) {
  ScenarioInfo info;
  info.name = m.name ? m.name : "";
  info.model = m.model ? m.model : "";
  info.yaml = m.yaml ? m.yaml : "";
  info.revision = m.revision;
  info.terrain = terrain::Terrain(m.ground_z);
  for (uint32_t i = 0; i < m.terrain._length; ++i) {
    const auto& t = m.terrain._buffer[i];
    terrain::TerrainObject o;
    o.id = t.id ? t.id : "";
    o.type = t.object_type == 2 ? terrain::ObjectType::overhead
                                : (t.object_type == 1 ? terrain::ObjectType::slope : terrain::ObjectType::box);
    o.center_xy_m = {t.center[0], t.center[1]};
    o.yaw_rad = t.yaw;
    o.half_size_m = {t.half_size[0], t.half_size[1]};
    o.bottom_z_m = t.bottom_z;
    o.top_z_m = t.top_z;
    o.top_slope = t.top_slope;
    o.floating = t.floating;
    info.terrain.add(o);  // throws TerrainError for an object the terrain refuses (named)
  }
  return info;
}

dds_return_t writePlan(dds_entity_t writer, const PlanInfo& p) {
  std::vector<walk_msg_dds__PlannedFootstep_> steps(p.footsteps.size());
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const PlannedFootstep& f = p.footsteps[i];
    steps[i].robot_side = f.side;
    toDds(f.X_WSole, steps[i].sole);
    steps[i].lift_off_time = f.lift_off_s;
    steps[i].touch_down_time = f.touch_down_s;
    steps[i].transfer_end_time = f.transfer_end_s;
  }
  std::vector<walk_msg_dds__SupportPhase_> phases(p.phases.size());
  for (std::size_t i = 0; i < phases.size(); ++i) {
    const PlannedPhase& f = p.phases[i];
    phases[i] = {f.phase, f.stance, f.step, f.t0_s, f.t1_s};
  }
  walk_msg_dds__FootstepPlan_ m{};
  m.time = p.t_s;
  m.plan_id = p.plan_id;
  m.revision = p.revision;
  m.kind = p.kind;
  m.replanned = p.replanned;
  m.start_time = p.start_s;
  m.end_time = p.end_s;
  toDds(p.X_WSoleInitial[0], m.initial_sole[0]);
  toDds(p.X_WSoleInitial[1], m.initial_sole[1]);
  m.footsteps._length = m.footsteps._maximum = static_cast<uint32_t>(steps.size());
  m.footsteps._buffer = steps.data();
  m.footsteps._release = false;
  m.phases._length = m.phases._maximum = static_cast<uint32_t>(phases.size());
  m.phases._buffer = phases.data();
  m.phases._release = false;
  return dds_write(writer, &m);
}

PlanInfo fromDds(const walk_msg_dds__FootstepPlan_& m) {
  PlanInfo p;
  p.t_s = m.time;
  p.plan_id = m.plan_id;
  p.revision = m.revision;
  p.kind = m.kind;
  p.replanned = m.replanned;
  p.start_s = m.start_time;
  p.end_s = m.end_time;
  p.X_WSoleInitial[0] = fromDds(m.initial_sole[0]);
  p.X_WSoleInitial[1] = fromDds(m.initial_sole[1]);
  for (uint32_t i = 0; i < m.footsteps._length; ++i) {
    const auto& f = m.footsteps._buffer[i];
    p.footsteps.push_back({f.robot_side, fromDds(f.sole), f.lift_off_time, f.touch_down_time, f.transfer_end_time});
  }
  for (uint32_t i = 0; i < m.phases._length; ++i) {
    const auto& f = m.phases._buffer[i];
    p.phases.push_back({f.phase, f.stance_side, f.step_index, f.start_time, f.end_time});
  }
  return p;
}

dds_return_t writeState(dds_entity_t writer, const StateSample& s, walk_msg_dds__RobotState_& m) {
  m.time = s.t_s;
  m.cycle = s.cycle;
  m.mode = s.mode;
  m.support_phase = s.support_phase;
  m.stance_side = s.stance_side;
  m.step_index = s.step_index;
  m.steps_total = s.steps_total;
  toDds(s.X_WPelvis, m.base);
  auto seq = [](dds_sequence_double& out, const Eigen::VectorXd& v) {
    out._length = out._maximum = static_cast<uint32_t>(v.size());
    out._buffer = const_cast<double*>(v.data());
    out._release = false;
  };
  seq(m.q, s.q);
  seq(m.q_dot, s.q_dot);
  seq(m.tau, s.tau);
  seq(m.q_command, s.q_command);
  seq(m.q_dot_command, s.q_dot_command);
  put3(s.p_WCogPlanned, m.cog_planned);
  put3(s.p_WCogActual, m.cog_actual);
  put3(s.p_WZmpRef, m.zmp_reference);
  put3(s.p_WZmpModel, m.zmp_model);
  put3(s.p_WZmpMeasured, m.zmp_measured);
  m.zmp_measured_valid = s.zmp_measured_valid;
  for (int f = 0; f < 2; ++f)
    for (int i = 0; i < 3; ++i) {
      m.foot_wrench[f].force[i] = s.foot_wrench[f][i];
      m.foot_wrench[f].torque[i] = s.foot_wrench[f][3 + i];
    }
  toDds(s.X_WSole[0], m.sole[0]);
  toDds(s.X_WSole[1], m.sole[1]);
  return dds_write(writer, &m);
}

}  // namespace walk::server
