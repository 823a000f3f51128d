#include "trajectory.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace walk::sim_tool {
namespace {

using nlohmann::json;

json vec3(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
json pose(const Pose& X) {
  const Eigen::Quaterniond q(X.R);
  return {{"p", vec3(X.p)}, {"q", {q.x(), q.y(), q.z(), q.w()}}};
}
json vector(const Eigen::VectorXd& v) {
  json a = json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

}  // namespace

TrajectoryRecorder::TrajectoryRecorder(const scenario::ScenarioRun&, double hz) {
  if (!(hz > 0.0) || !std::isfinite(hz)) throw std::invalid_argument("trajectory rate must be > 0 Hz");
  period_s_ = 1.0 / hz;
}

void TrajectoryRecorder::sample(const scenario::ScenarioRun& run, bool last) {
  const double t = run.time();
  if (!last && t + 1e-9 < next_s_) return;
  next_s_ = t + period_s_;
  const sim::World& world = run.robot().world();
  const Model& model = run.trueModel();
  Eigen::VectorXd q(model.nq()), q_dot(model.nq());
  world.jointState(q, q_dot);
  json f;
  f["t"] = t;
  f["mode"] = run.robot().fallen() ? 3 : (run.done() ? 0 : 1);
  const control::CycleRecord& rec = run.controller().lastRecord();
  f["phase"] = rec.phase == gait::SupportPhase::ssp ? 1 : 0;
  f["stance"] = index(rec.stance);
  f["step"] = rec.step;
  f["steps"] = run.plan().steps.size();
  f["pelvis"] = pose(world.pelvisPose());
  json soles = json::array();
  for (int s = 0; s < 2; ++s) {
    const Leg& leg = model.legs[static_cast<std::size_t>(s)];
    soles.push_back(pose(world.bodyPose(leg.foot_body) * model.frames[static_cast<std::size_t>(leg.sole_frame)].X_BF));
  }
  f["soles"] = soles;
  f["q"] = vector(q);
  f["q_dot"] = vector(q_dot);
  f["q_cmd"] = vector(run.lastCommand().q_target);
  f["cog_planned"] = vec3(rec.p_WCogPlanned);
  f["cog"] = vec3(world.cog_W());
  f["zmp_ref"] = vec3(rec.p_WZmpRef);
  f["zmp_model"] = vec3(rec.p_WZmpModel);
  f["zmp"] = vec3(rec.p_WZmpMeasured);
  f["zmp_valid"] = rec.zmp_measured_valid;
  frames_.push_back(std::move(f));
}

nlohmann::json TrajectoryRecorder::toJson(const scenario::ScenarioRun& run) const {
  const Model& model = run.trueModel();
  nlohmann::json joints = nlohmann::json::array();
  for (std::size_t b = 1; b < model.bodies.size(); ++b) joints.push_back(model.bodies[b].joint_name);
  // The footsteps at their landing poses with the schedule's times (the gait starts at t = 0).
  const gait::GaitTrajectory& g = run.gait();
  const auto& steps = run.plan().steps;
  const auto& iv = g.schedule.intervals();
  nlohmann::json footsteps = nlohmann::json::array();
  for (std::size_t i = 0; i < steps.size() && i + 1 < g.footholds.size(); ++i) {
    const int k = g.schedule.sspOfStep(static_cast<int>(i));
    const auto& ssp = iv[static_cast<std::size_t>(k)];
    const double transfer_end = static_cast<std::size_t>(k + 1) < iv.size() ? iv[static_cast<std::size_t>(k + 1)].t1_s : ssp.t1_s;
    footsteps.push_back({{"index", i},
                         {"side", steps[i].side == Side::Left ? "left" : "right"},
                         {"sole", pose(g.footholds[i + 1][index(steps[i].side)])},
                         {"lift_off", ssp.t0_s},
                         {"touch_down", ssp.t1_s},
                         {"transfer_end", transfer_end}});
  }
  nlohmann::json objects = nlohmann::json::array();
  const terrain::Terrain& terrain = run.robot().world().terrain();
  for (const auto& o : terrain.objects())
    objects.push_back({{"id", o.id},
                       {"kind", terrain::objectTypeName(o.type)},
                       {"center", {o.center_xy_m.x(), o.center_xy_m.y()}},
                       {"yaw", o.yaw_rad},
                       {"half", {o.half_size_m.x(), o.half_size_m.y()}},
                       {"bottom", o.bottom_z_m},
                       {"top", o.top_z_m},
                       {"slope", o.top_slope},
                       {"floating", o.floating}});
  return {{"hz", 1.0 / period_s_},
          {"joints", joints},
          {"frames", frames_},
          {"footsteps", footsteps},
          {"terrain", {{"ground_z", terrain.groundPlaneZ()}, {"objects", objects}}}};
}

}  // namespace walk::sim_tool
