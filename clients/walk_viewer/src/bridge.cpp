#include "walk/viewer/bridge.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <thread>

#include <Eigen/Geometry>

#include "walk/gait/gait_limits.hpp"
#include "walk/model/data_dir.hpp"
#include "walk/model/urdf_loader.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/server/events.hpp"
#include "walk/server/session_scenario.hpp"

namespace walk::viewer {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

double nowS() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Appends numbers with enough digits for mm / mrad and no locale.
void num(std::string& out, double v) {
  char buf[32];
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  const int n = std::snprintf(buf, sizeof buf, "%.5g", v);
  out.append(buf, static_cast<std::size_t>(n));
}
void vec(std::string& out, const double* v, int n) {
  out += '[';
  for (int i = 0; i < n; ++i) {
    if (i) out += ',';
    num(out, v[i]);
  }
  out += ']';
}
void vec3(std::string& out, const Eigen::Vector3d& v) { vec(out, v.data(), 3); }
void pose(std::string& out, const Pose& X) {
  const Eigen::Quaterniond q(X.R);
  out += "{\"p\":";
  vec3(out, X.p);
  out += ",\"q\":[";
  num(out, q.x());
  out += ',';
  num(out, q.y());
  out += ',';
  num(out, q.z());
  out += ',';
  num(out, q.w());
  out += "]}";
}
json poseJson(const Pose& X) {
  const Eigen::Quaterniond q(X.R);
  return {{"p", {X.p.x(), X.p.y(), X.p.z()}}, {"q", {q.x(), q.y(), q.z(), q.w()}}};
}

const char* walkingName(std::uint8_t s) { return server::walking_status::name(s); }

bool finite3(const json& v) {
  if (!v.is_array() || v.size() != 3) return false;
  for (const auto& x : v)
    if (!x.is_number() || !std::isfinite(x.get<double>())) return false;
  return true;
}
Eigen::Vector3d vec3Of(const json& v) { return {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()}; }
double numberOr(const json& m, const char* key, double fallback) {
  return m.contains(key) && m[key].is_number() ? m[key].get<double>() : fallback;
}

// Convex hull (Andrew's monotone chain), counter-clockwise.
std::vector<Eigen::Vector2d> hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) { return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y()); });
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

}  // namespace

RobotView robotView(const std::string& model_arg) {
  RobotView v;
  v.urdf_path = resolveRobotUrdf(model_arg);
  const Model model = loadRobot(model_arg);
  v.model_name = model.name;
  v.urdf_url = "/robot/" + fs::path(v.urdf_path).filename().string();
  v.root_link = model.bodies.front().name;
  for (std::size_t b = 1; b < model.bodies.size(); ++b) v.joints.push_back(model.bodies[b].joint_name);
  if (model.hasLegs()) {
    const gait::GaitLimits g = gait::gaitLimitsFromModel(model);
    v.foot_min_S = g.foot_min_S;
    v.foot_max_S = g.foot_max_S;
    v.leg_length_m = g.leg_length_m;
  }
  // The packages the mesh URIs name (package://NAME/...), served under /pkg/NAME/, and the files.
  std::ifstream in(v.urdf_path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string base_dir = fs::path(v.urdf_path).parent_path().string();
  v.files[v.urdf_url] = v.urdf_path;
  const std::regex re("filename\\s*=\\s*[\"']([^\"']+)[\"']");
  const std::regex image_re("<init_from>([^<]+)</init_from>");
  for (auto it = std::sregex_iterator(text.begin(), text.end(), re); it != std::sregex_iterator(); ++it) {
    const std::string uri = (*it)[1];
    std::string url;
    if (uri.rfind("package://", 0) == 0) {
      const std::string rest = uri.substr(10);
      const std::string name = rest.substr(0, rest.find('/'));
      if (!v.package_dirs.count(name)) {
        const std::string dir = name == "walk" ? dataDir() : findRosPackage(name, base_dir);
        if (dir.empty()) continue;  // loadRobot above fails for a mesh of an unknown package
        v.package_dirs[name] = dir;
        v.package_urls[name] = "/pkg/" + name;
      }
      url = "/pkg/" + rest;
    } else if (uri.find("://") == std::string::npos && !fs::path(uri).is_absolute()) {
      url = "/robot/" + uri;
    } else {
      continue;  // file:// and absolute paths are not served (the page cannot name them)
    }
    const std::string file = resolveMeshPath(uri, base_dir);
    v.files[url] = file;
    if (fs::path(file).extension() == ".dae") {
      std::ifstream dae(file);
      const std::string d((std::istreambuf_iterator<char>(dae)), std::istreambuf_iterator<char>());
      for (auto m = std::sregex_iterator(d.begin(), d.end(), image_re); m != std::sregex_iterator(); ++m) {
        const std::string image = (*m)[1];
        const std::string img_file = resolveUnder(fs::path(file).parent_path().string(), image);
        if (!img_file.empty()) v.files[url.substr(0, url.rfind('/') + 1) + image] = img_file;
      }
    }
  }
  return v;
}

std::vector<Eigen::Vector2d> supportPolygon(const RobotView& robot, const server::StateMsg& s) {
  std::vector<Eigen::Vector2d> corners;
  for (int side = 0; side < 2; ++side) {
    const bool in_contact = s.support_phase == 0 || s.stance_side == side;
    if (!in_contact) continue;
    // The rectangle is the left foot's; the right one is its mirror image.
    const double y_lo = side == 0 ? robot.foot_min_S.y() : -robot.foot_max_S.y();
    const double y_hi = side == 0 ? robot.foot_max_S.y() : -robot.foot_min_S.y();
    for (double x : {robot.foot_min_S.x(), robot.foot_max_S.x()})
      for (double y : {y_lo, y_hi}) corners.push_back((s.X_WSole[static_cast<std::size_t>(side)] * Eigen::Vector3d(x, y, 0)).head<2>());
  }
  return hull(std::move(corners));
}

std::string stateJson(const RobotView& robot, const server::StateMsg& s) {
  std::string o;
  o.reserve(512 + 24 * (s.q.size() + s.q_dot.size()));
  o += "{\"type\":\"state\",\"t\":";
  num(o, s.t_s);
  o += ",\"cycle\":" + std::to_string(s.cycle);
  o += ",\"mode\":" + std::to_string(s.mode);
  o += ",\"phase\":" + std::to_string(s.support_phase);
  o += ",\"stance\":" + std::to_string(s.stance_side);
  o += ",\"step\":" + std::to_string(s.step_index);
  o += ",\"steps\":" + std::to_string(s.steps_total);
  o += ",\"pelvis\":";
  pose(o, s.X_WPelvis);
  o += ",\"soles\":[";
  pose(o, s.X_WSole[0]);
  o += ',';
  pose(o, s.X_WSole[1]);
  o += "],\"q\":";
  vec(o, s.q.data(), static_cast<int>(s.q.size()));
  o += ",\"q_dot\":";
  vec(o, s.q_dot.data(), static_cast<int>(s.q_dot.size()));
  o += ",\"q_cmd\":";
  vec(o, s.q_command.data(), static_cast<int>(s.q_command.size()));
  o += ",\"q_dot_cmd\":";
  vec(o, s.q_dot_command.data(), static_cast<int>(s.q_dot_command.size()));
  o += ",\"cog_planned\":";
  vec3(o, s.p_WCogPlanned);
  o += ",\"cog\":";
  vec3(o, s.p_WCogActual);
  o += ",\"zmp_ref\":";
  vec3(o, s.p_WZmpRef);
  o += ",\"zmp_model\":";
  vec3(o, s.p_WZmpModel);
  o += ",\"zmp\":";
  vec3(o, s.p_WZmpMeasured);
  o += s.zmp_measured_valid ? ",\"zmp_valid\":true" : ",\"zmp_valid\":false";
  o += ",\"support\":[";
  const auto poly = supportPolygon(robot, s);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    if (i) o += ',';
    vec(o, poly[i].data(), 2);
  }
  o += "]}";
  return o;
}

std::string terrainJson(const terrain::Terrain& t, std::uint64_t revision, bool known, const std::string& note) {
  json objs = json::array();
  for (const auto& o : t.objects()) {
    const char* kind = o.type == terrain::ObjectType::overhead ? "overhead" : (o.top_slope != 0.0 ? "slope" : "box");
    objs.push_back({{"id", o.id},
                    {"kind", kind},
                    {"center", {o.center_xy_m.x(), o.center_xy_m.y()}},
                    {"yaw", o.yaw_rad},
                    {"half", {o.half_size_m.x(), o.half_size_m.y()}},
                    {"bottom", o.bottom_z_m},
                    {"top", o.top_z_m},
                    {"slope", o.top_slope}});
  }
  return json{{"type", "terrain"}, {"revision", revision}, {"ground_z", t.groundPlaneZ()}, {"objects", objs},
              {"known", known}, {"note", note}}
      .dump();
}

Bridge::Bridge(BridgeOptions options, RobotView robot, Gateway& gateway)
    : options_(std::move(options)), robot_(std::move(robot)), gateway_(gateway) {
  if (options_.scenarios_dir.empty()) options_.scenarios_dir = dataDir() + "/scenarios";
  for (const std::string& file : scenario::listScenarioFiles(options_.scenarios_dir)) {
    try {
      const YAML::Node doc = YAML::LoadFile(file);
      const std::string r = doc["robot"] ? doc["robot"].as<std::string>() : "";
      bool ours = r == robot_.model_name;
      if (!ours && isUrdfPath(r)) ours = absoluteRobotPath(r, fs::path(file).parent_path().string()) == robot_.urdf_path;
      if (ours) scenario_names_.push_back(fs::path(file).stem().string());
    } catch (const std::exception&) {
      // A file that does not parse is not offered (the server would name its error on load).
    }
  }
  if (!options_.record_path.empty()) {
    record_.open(options_.record_path);
    if (!record_) throw std::runtime_error("walk-viewer: cannot write the recording " + options_.record_path);
    json header = json::parse(helloJson(false));
    header["type"] = "recording";
    header["urdf_path"] = robot_.urdf_path;
    header["files"] = robot_.files;
    record_ << header.dump() << '\n';
  }
  snap_terrain_ = terrainJson(terrain_, 0, true, "");
  snap_steps_ = stepsJson();
}

Bridge::~Bridge() = default;

std::string Bridge::helloJson(bool commander) const {
  return json{{"type", "hello"},
              {"mode", "live"},
              {"robot", options_.robot},
              {"model", robot_.model_name},
              {"urdf", robot_.urdf_url},
              {"packages", robot_.package_urls},
              {"root_link", robot_.root_link},
              {"joints", robot_.joints},
              {"foot_min", {robot_.foot_min_S.x(), robot_.foot_min_S.y()}},
              {"foot_max", {robot_.foot_max_S.x(), robot_.foot_max_S.y()}},
              {"leg_length_m", robot_.leg_length_m},
              {"commander", commander},
              {"state_hz", options_.state_hz},
              {"scenarios", scenario_names_}}
      .dump();
}

std::string Bridge::stepsJson() const {
  json steps = json::array();
  for (const auto& s : steps_)
    steps.push_back({{"plan", s.plan_id},
                     {"index", s.step_index},
                     {"status", s.status == server::footstep_status::kCompleted ? "completed" : "started"},
                     {"side", s.side == 0 ? "left" : "right"},
                     {"desired", poseJson(s.desired)},
                     {"actual", poseJson(s.actual)}});
  return json{{"type", "steps"}, {"steps", steps}}.dump();
}

void Bridge::opened(std::uint64_t session, bool commander) {
  gateway_.sendTo(session, helloJson(commander));
  std::lock_guard<std::mutex> lock(snapshot_mutex_);
  if (!snap_scenario_.empty()) gateway_.sendTo(session, snap_scenario_);
  gateway_.sendTo(session, snap_terrain_);
  gateway_.sendTo(session, snap_steps_);
  if (!snap_plan_.empty()) gateway_.sendTo(session, snap_plan_);
  if (!snap_walking_.empty()) gateway_.sendTo(session, snap_walking_);
  for (const auto& a : snap_alarms_) gateway_.sendTo(session, a);
}

void Bridge::handle(const ClientMessage& m) {
  if (!m.commander) {
    std::int64_t id = 0;
    std::string op;
    try {
      const json j = json::parse(m.text);
      if (j.contains("id") && j["id"].is_number_integer()) id = j["id"].get<std::int64_t>();
      if (j.contains("op") && j["op"].is_string()) op = j["op"].get<std::string>();
    } catch (const json::exception&) {
    }
    reply(m.session, id, op, false,
          "this page has no command token: it can watch but not command (open the address walk-viewer printed at start, "
          "with ?token=...)",
          "gateway");
    return;
  }
  std::lock_guard<std::mutex> lock(inbox_mutex_);
  if (inbox_.size() >= 1000) {
    reply(m.session, 0, "", false, "walk-viewer is busy: more than 1000 page commands waiting; send it later", "gateway");
    return;
  }
  inbox_.push_back(m);
}

void Bridge::reply(std::uint64_t session, std::int64_t id, const std::string& op, bool accepted, const std::string& reason,
                   const std::string& by) {
  gateway_.sendTo(session, json{{"type", "reply"}, {"id", id}, {"op", op}, {"accepted", accepted}, {"reason", reason}, {"by", by}}.dump());
}

void Bridge::publish(std::string text, bool droppable) {
  if (record_.is_open()) record_ << text << '\n';
  gateway_.broadcast(std::move(text), droppable);
}

void Bridge::process(const ClientMessage& m) {
  json j;
  try {
    j = json::parse(m.text);
  } catch (const json::exception& e) {
    return reply(m.session, 0, "", false, std::string("the message is not JSON: ") + e.what(), "gateway");
  }
  const std::int64_t id = j.contains("id") && j["id"].is_number_integer() ? j["id"].get<std::int64_t>() : 0;
  if (!j.contains("op") || !j["op"].is_string()) return reply(m.session, id, "", false, "the message has no string 'op'", "gateway");
  const std::string op = j["op"].get<std::string>();
  auto refuse = [&](const std::string& why) { reply(m.session, id, op, false, why, "gateway"); };
  Pending p{m.session, id, op, false};
  server::Request req;
  try {
    if (op == "route") {
      server::RouteRequest r;
      if (!j.contains("waypoints") || !j["waypoints"].is_array() || j["waypoints"].empty())
        return refuse("route needs 'waypoints': [[x, y, yaw], ...]");
      for (const auto& w : j["waypoints"]) {
        if (!finite3(w)) return refuse("route: every waypoint is [x_m, y_m, yaw_rad] of finite numbers");
        r.waypoints.push_back({w[0].get<double>(), w[1].get<double>(), w[2].get<double>()});
      }
      r.execution_mode = j.value("queue", false) ? server::execution_mode::kQueue : server::execution_mode::kOverride;
      req = r;
    } else if (op == "add_box" || op == "move" || op == "remove") {
      server::TerrainEditRequest r;
      if (!j.contains("object_id") || !j["object_id"].is_string()) return refuse(op + " needs a string 'object_id'");
      r.object_id = j["object_id"].get<std::string>();
      if (op == "add_box") {
        if (!finite3(j.value("center", json())) || !finite3(j.value("size", json())))
          return refuse("add_box needs 'center' and 'size': [x, y, z] in m");
        r.action = server::terrain_action::kAdd;
        r.center_m = vec3Of(j["center"]);
        r.size_m = vec3Of(j["size"]);
        r.yaw_rad = numberOr(j, "yaw", 0.0);
      } else if (op == "move") {
        if (!finite3(j.value("delta", json()))) return refuse("move needs 'delta': [dx, dy, dz] in m");
        r.action = server::terrain_action::kMove;
        r.delta_m = vec3Of(j["delta"]);
        r.delta_yaw_rad = numberOr(j, "delta_yaw", 0.0);
      } else {
        r.action = server::terrain_action::kRemove;
      }
      req = r;
    } else if (op == "reset") {
      server::LoadScenarioRequest r;
      r.reset = true;
      p.reset = true;
      req = r;
    } else if (op == "load") {
      server::LoadScenarioRequest r;
      if (!j.contains("name") || !j["name"].is_string()) return refuse("load needs a scenario 'name'");
      r.name = j["name"].get<std::string>();
      req = r;
    } else {
      static const std::map<std::string, std::uint8_t> commands = {
          {"pause", server::command::kPause},          {"resume", server::command::kResume},
          {"abort", server::command::kAbort},          {"take_control", server::command::kTakeControl},
          {"release_control", server::command::kReleaseControl}, {"run", server::command::kRun},
          {"ping", server::command::kPing}};
      auto it = commands.find(op);
      if (it == commands.end())
        return refuse("unknown op '" + op +
                      "' (route, add_box, move, remove, pause, resume, abort, reset, load, run, take_control, release_control)");
      server::CommandRequest r;
      r.command = it->second;
      req = r;
    }
  } catch (const json::exception& e) {
    return refuse(op + ": " + e.what());
  }
  const std::uint64_t seq = client_->send(req);
  if (seq == 0) return refuse("the request could not be written to DDS");
  pending_[seq] = std::move(p);
  pending_[seq].id = id;
  (void)nowS;
}

void Bridge::updateScenario(const server::ScenarioInfo& info) {
  // The server's terrain as it holds it now: after a load, a reset and every edit by any client.
  const bool other_scenario = info.name != scenario_name_ || info.yaml != scenario_source_;
  scenario_name_ = info.name;
  scenario_source_ = info.yaml;
  terrain_ = info.terrain;
  if (other_scenario) steps_.clear();
  const std::string t = terrainJson(terrain_, info.revision, true, "");
  const std::string sc = json{{"type", "scenario"}, {"name", info.name}, {"model", info.model}, {"revision", info.revision}}.dump();
  const std::string st = stepsJson();
  {
    std::lock_guard<std::mutex> lock(snapshot_mutex_);
    snap_terrain_ = t;
    snap_scenario_ = sc;
    snap_steps_ = st;
  }
  publish(sc, false);
  publish(t, false);
  if (other_scenario) publish(st, false);
}

std::string planJson(const server::PlanInfo& p) {
  json steps = json::array();
  for (std::size_t i = 0; i < p.footsteps.size(); ++i) {
    const auto& f = p.footsteps[i];
    steps.push_back({{"index", i},
                     {"side", f.side == 0 ? "left" : "right"},
                     {"sole", poseJson(f.X_WSole)},
                     {"lift_off", f.lift_off_s},
                     {"touch_down", f.touch_down_s},
                     {"transfer_end", f.transfer_end_s}});
  }
  json phases = json::array();
  for (const auto& ph : p.phases)
    phases.push_back({{"phase", ph.phase == 1 ? "SSP" : "DSP"}, {"stance", ph.stance == 0 ? "left" : "right"}, {"step", ph.step},
                      {"t0", ph.t0_s}, {"t1", ph.t1_s}});
  return json{{"type", "plan"},
              {"plan", p.plan_id},
              {"revision", p.revision},
              {"kind", server::plan_kind::name(p.kind)},
              {"replanned", p.replanned},
              {"t", p.t_s},
              {"start", p.start_s},
              {"end", p.end_s},
              {"initial_soles", {poseJson(p.X_WSoleInitial[0]), poseJson(p.X_WSoleInitial[1])}},
              {"footsteps", steps},
              {"phases", phases}}
      .dump();
}

void Bridge::updatePlan(const server::PlanInfo& plan) {
  if (plan.kind == server::plan_kind::kNone) steps_.clear();  // a load or reset: the old walk's steps go
  std::string text = planJson(plan);
  const std::string st = stepsJson();
  {
    std::lock_guard<std::mutex> lock(snapshot_mutex_);
    snap_plan_ = text;
    snap_steps_ = st;
  }
  publish(std::move(text), false);
  if (plan.kind == server::plan_kind::kNone) publish(st, false);
}

bool Bridge::run(const std::atomic<bool>& stop) {
  server::ClientOptions co;
  co.robot = options_.robot;
  co.domain_id = options_.domain_id;
  co.dds_config = options_.dds_config;
  co.client_id = "walk-viewer-" + std::to_string(::getpid());
  client_.emplace(co);
  if (!client_->waitForServer(options_.connect_timeout_s)) return false;
  const double period = 1.0 / std::max(1.0, options_.state_hz);
  double last_state = 0.0;
  while (!stop.load()) {
    std::vector<ClientMessage> inbox;
    {
      std::lock_guard<std::mutex> lock(inbox_mutex_);
      inbox.swap(inbox_);
    }
    for (const auto& m : inbox) process(m);

    for (auto it = pending_.begin(); it != pending_.end();) {
      auto r = client_->waitReply(it->first, 0.0);
      if (!r) {
        ++it;
        continue;
      }
      const Pending& p = it->second;
      reply(p.session, p.id, p.op, r->accepted, r->reason, "server");
      it = pending_.erase(it);
    }

    try {
      if (auto info = client_->scenario(0.0)) updateScenario(*info);
    } catch (const std::exception& e) {
      // An object this side's terrain refuses: the page keeps the last terrain and says why.
      std::string text = terrainJson(terrain_, 0, false, std::string("the server's terrain could not be read: ") + e.what());
      {
        std::lock_guard<std::mutex> lock(snapshot_mutex_);
        snap_terrain_ = text;
      }
      publish(std::move(text), false);
    }
    if (auto plan = client_->plan(0.0)) updatePlan(*plan);

    for (const auto& w : client_->takeWalkingStatus()) {
      if (w.status == server::walking_status::kStarted && w.plan_id != steps_plan_) steps_.clear();
      steps_plan_ = std::max(steps_plan_, w.plan_id);
      std::string text = json{{"type", "walking"},
                              {"t", w.t_s},
                              {"plan", w.plan_id},
                              {"status", walkingName(w.status)},
                              {"steps_completed", w.steps_completed},
                              {"steps_total", w.steps_total},
                              {"replan_latency_s", w.replan_latency_s},
                              {"detail", w.detail},
                              {"zmp_error_mean_m", w.zmp_error_mean_m},
                              {"zmp_error_max_m", w.zmp_error_max_m}}
                             .dump();
      {
        std::lock_guard<std::mutex> lock(snapshot_mutex_);
        snap_walking_ = text;
      }
      publish(std::move(text), false);
    }
    auto steps = client_->takeFootstepStatus();
    if (!steps.empty()) {
      for (auto& s : steps) {
        auto same = std::find_if(steps_.begin(), steps_.end(),
                                 [&](const auto& o) { return o.plan_id == s.plan_id && o.step_index == s.step_index; });
        if (same != steps_.end()) *same = s;
        else steps_.push_back(s);
      }
      if (steps_.size() > 200) steps_.erase(steps_.begin(), steps_.end() - 200);
      std::string text = stepsJson();
      {
        std::lock_guard<std::mutex> lock(snapshot_mutex_);
        snap_steps_ = text;
      }
      publish(std::move(text), false);
    }
    for (const auto& a : client_->takeAlarms()) {
      std::string text = json{{"type", "alarm"}, {"t", a.t_s}, {"kind", server::alarm_kind::name(a.kind)}, {"source", a.source},
                              {"message", a.message}}
                             .dump();
      {
        std::lock_guard<std::mutex> lock(snapshot_mutex_);
        snap_alarms_.push_back(text);
        if (snap_alarms_.size() > 20) snap_alarms_.erase(snap_alarms_.begin());
      }
      publish(std::move(text), false);
    }

    const double now = nowS();
    if (now - last_state >= period) {
      if (auto s = client_->latestState(0.0)) {
        publish(stateJson(robot_, *s), true);
        ++states_forwarded_;
        last_state = now;
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  if (record_.is_open()) record_.flush();
  return true;
}

}  // namespace walk::viewer
