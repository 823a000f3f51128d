#include "walk/viewer/report_replay.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include <Eigen/Geometry>

#include "walk/model/urdf_loader.hpp"
#include "walk/server/events.hpp"
#include "walk/terrain/terrain.hpp"
#include "walk/viewer/bridge.hpp"

namespace walk::viewer {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

[[noreturn]] void bad(const std::string& what) { throw std::runtime_error("walk-viewer: scenario report: " + what); }

double number(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number() || !std::isfinite(j[key].get<double>()))
    bad(where + ": '" + key + "' is not a finite number");
  return j[key].get<double>();
}
Eigen::VectorXd numbers(const json& j, const char* key, const std::string& where, int n = -1) {
  if (!j.contains(key) || !j[key].is_array() || (n >= 0 && static_cast<int>(j[key].size()) != n))
    bad(where + ": '" + key + "' is not an array" + (n >= 0 ? " of " + std::to_string(n) + " numbers" : std::string()));
  Eigen::VectorXd v(static_cast<Eigen::Index>(j[key].size()));
  for (std::size_t i = 0; i < j[key].size(); ++i) {
    const json& x = j[key][i];
    if (!x.is_number() || !std::isfinite(x.get<double>())) bad(where + ": '" + key + "' has an entry that is not a finite number");
    v[static_cast<Eigen::Index>(i)] = x.get<double>();
  }
  return v;
}
Pose pose(const json& j, const std::string& where) {
  if (!j.is_object()) bad(where + ": not a pose {p, q}");
  const Eigen::VectorXd p = numbers(j, "p", where, 3), q = numbers(j, "q", where, 4);
  Pose X;
  X.p = p;
  X.R = Eigen::Quaterniond(q[3], q[0], q[1], q[2]).normalized().toRotationMatrix();
  return X;
}
std::vector<double> stdVector(const Eigen::VectorXd& v) { return {v.data(), v.data() + v.size()}; }

}  // namespace

bool isScenarioReport(const std::string& text) {
  try {
    const json j = json::parse(text);
    return j.is_object() && j.contains("runs") && j["runs"].is_array();
  } catch (const json::exception&) {
    return false;
  }
}

std::vector<std::string> reportRecording(const json& report, const std::string& report_path, const std::string& run_name,
                                         const std::string& model) {
  if (!report.is_object() || !report.contains("runs") || !report["runs"].is_array()) bad("no 'runs' array");
  const json* run = nullptr;
  std::string names;
  for (const json& r : report["runs"]) {
    const std::string name = r.value("scenario", "");
    names += (names.empty() ? "" : ", ") + name;
    if (run_name.empty() ? r.contains("trajectory") : name == run_name) {
      run = &r;
      break;
    }
  }
  if (!run) {
    if (run_name.empty())
      bad(report_path + " has no run with a trajectory (runs: " + names + "); write one with walk-sim run --trajectory-hz 20");
    bad("no run '" + run_name + "' in " + report_path + " (runs: " + names + ")");
  }
  const std::string name = run->value("scenario", "");
  if (!run->contains("trajectory") || !(*run)["trajectory"].is_object())
    bad("run '" + name + "' has no trajectory (walk-sim run without --trajectory-hz, or a walk-scenarios report); run walk-sim run with --trajectory-hz 20");
  const json& tr = (*run)["trajectory"];

  // The robot: as the scenario names it (a URDF path relative to the scenario file), or --model.
  std::string robot = model;
  if (robot.empty()) {
    robot = run->value("robot", "");
    if (isUrdfPath(robot)) robot = absoluteRobotPath(robot, fs::path(run->value("source", "")).parent_path().string());
  }
  if (robot.empty()) bad("run '" + name + "' names no robot: give --model");
  const RobotView view = robotView(robot);
  const json joints = tr.value("joints", json::array());
  if (joints != json(view.joints))
    bad("run '" + name + "': its " + std::to_string(joints.size()) + " joints are not those of the robot '" + view.model_name +
        "' (" + std::to_string(view.joints.size()) + "): give the run's robot with --model");

  const bool passed = run->value("passed", false);
  const std::string summary = run->value("summary", "");
  std::vector<std::string> lines;
  json header = {{"type", "recording"},
                 {"robot", name},
                 {"model", view.model_name},
                 {"urdf", view.urdf_url},
                 {"packages", view.package_urls},
                 {"root_link", view.root_link},
                 {"joints", view.joints},
                 {"foot_min", {view.foot_min_S.x(), view.foot_min_S.y()}},
                 {"foot_max", {view.foot_max_S.x(), view.foot_max_S.y()}},
                 {"leg_length_m", view.leg_length_m},
                 {"state_hz", tr.value("hz", 20.0)},
                 {"scenarios", json::array()},
                 {"urdf_path", view.urdf_path},
                 {"files", view.files},
                 {"report", {{"file", report_path}, {"run", name}, {"passed", passed}, {"summary", summary}}}};
  lines.push_back(header.dump());
  lines.push_back(json{{"type", "scenario"}, {"name", name}, {"model", view.model_name}, {"revision", 1},
                       {"verdict", passed ? "passed" : "failed"}}
                      .dump());

  // Terrain: the objects as the run had them (checked by the engine's Terrain).
  const json& tj = tr.value("terrain", json::object());
  terrain::Terrain terrain(tj.value("ground_z", 0.0));
  for (const json& o : tj.value("objects", json::array())) {
    const std::string where = "run '" + name + "' terrain object '" + o.value("id", "") + "'";
    terrain::TerrainObject t;
    t.id = o.value("id", "");
    const std::string kind = o.value("kind", "box");
    t.type = kind == "overhead" ? terrain::ObjectType::overhead : kind == "slope" ? terrain::ObjectType::slope : terrain::ObjectType::box;
    const Eigen::VectorXd c = numbers(o, "center", where, 2), h = numbers(o, "half", where, 2);
    t.center_xy_m = c;
    t.half_size_m = h;
    t.yaw_rad = number(o, "yaw", where);
    t.bottom_z_m = number(o, "bottom", where);
    t.top_z_m = number(o, "top", where);
    t.top_slope = number(o, "slope", where);
    t.floating = o.value("floating", false);
    terrain.add(t);
  }
  lines.push_back(terrainJson(terrain, 1, true, ""));

  // The planned footsteps (the run's footstep plan at its landing poses, the schedule's times).
  server::PlanInfo plan;
  plan.plan_id = 1;
  plan.revision = 1;
  plan.kind = server::plan_kind::kFootsteps;
  const json& frames = tr.value("frames", json::array());
  if (frames.empty()) bad("run '" + name + "': the trajectory has no frames");
  for (const json& f : tr.value("footsteps", json::array())) {
    const std::string where = "run '" + name + "' footstep " + std::to_string(plan.footsteps.size());
    server::PlannedFootstep p;
    p.side = f.value("side", "left") == "right" ? 1 : 0;
    p.X_WSole = pose(f.value("sole", json()), where);
    p.lift_off_s = number(f, "lift_off", where);
    p.touch_down_s = number(f, "touch_down", where);
    p.transfer_end_s = number(f, "transfer_end", where);
    plan.footsteps.push_back(p);
  }
  lines.push_back(planJson(plan));

  const int nq = static_cast<int>(view.joints.size());
  int index = 0;
  for (const json& f : frames) {
    const std::string where = "run '" + name + "' frame " + std::to_string(index);
    server::StateMsg s;
    s.t_s = number(f, "t", where);
    s.cycle = static_cast<std::uint64_t>(index++);
    s.mode = static_cast<std::uint8_t>(f.value("mode", 0));
    s.support_phase = static_cast<std::uint8_t>(f.value("phase", 0));
    s.stance_side = static_cast<std::uint8_t>(f.value("stance", 0));
    s.step_index = f.value("step", -1);
    s.steps_total = f.value("steps", 0);
    s.X_WPelvis = pose(f.value("pelvis", json()), where + " pelvis");
    if (!f.contains("soles") || !f["soles"].is_array() || f["soles"].size() != 2) bad(where + ": 'soles' is not two poses");
    s.X_WSole[0] = pose(f["soles"][0], where + " left sole");
    s.X_WSole[1] = pose(f["soles"][1], where + " right sole");
    s.q = stdVector(numbers(f, "q", where, nq));
    s.q_dot = stdVector(numbers(f, "q_dot", where, nq));
    if (f.contains("q_cmd")) s.q_command = stdVector(numbers(f, "q_cmd", where, nq));
    s.p_WCogPlanned = numbers(f, "cog_planned", where, 3);
    s.p_WCogActual = numbers(f, "cog", where, 3);
    s.p_WZmpRef = numbers(f, "zmp_ref", where, 3);
    s.p_WZmpModel = numbers(f, "zmp_model", where, 3);
    s.p_WZmpMeasured = numbers(f, "zmp", where, 3);
    s.zmp_measured_valid = f.value("zmp_valid", false);
    lines.push_back(stateJson(view, s));
  }
  const json& outcome = run->value("outcome", json::object());
  const int steps = static_cast<int>(plan.footsteps.size());
  lines.push_back(json{{"type", "walking"},
                       {"t", frames.back().value("t", 0.0)},
                       {"plan", 1},
                       {"status", outcome.value("fell", false) ? "fell" : (passed ? "completed" : "failed")},
                       {"steps_completed", passed ? steps : std::clamp(frames.back().value("step", 0), 0, steps)},
                       {"steps_total", steps},
                       {"replan_latency_s", 0.0},
                       {"detail", std::string(passed ? "report: passed: " : "report: failed: ") + summary},
                       {"zmp_error_mean_m", outcome.value("mean_zmp_error_m", 0.0)},
                       {"zmp_error_max_m", outcome.value("max_zmp_error_m", 0.0)}}
                      .dump());
  return lines;
}

}  // namespace walk::viewer
