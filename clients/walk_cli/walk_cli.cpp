// walk-cli: drive a walk-server over DDS (loopback by default).
//   walk-cli --robot walker load plans/small_stairs        # scenario by name (or --file x.yaml)
//   walk-cli --robot walker route 0.3,0,0 0.3,0.2,1.57      # waypoints x,y,yaw
//   walk-cli --robot walker steps scenarios/plans/small_flat_10.yaml [--queue]
//   walk-cli --robot walker terrain add block --center 0.3,0,0.01 --size 0.1,0.3,0.02
//   walk-cli --robot walker terrain move block --delta 0.05,0,0 | terrain remove block
//   walk-cli --robot walker pause | resume | abort | status | watch [--seconds 10]
// Exit codes: 0 accepted, 2 rejected (the reason is printed), 3 no server answered (timeout) or
// the server went away (its writers' liveliness lapsed: said within 1.5 s), 1 bad usage or input.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "walk/gait/footstep_plan.hpp"
#include "walk/server/client.hpp"
#include "walk/server/topics.hpp"

namespace {

using namespace walk::server;

constexpr int kExitRejected = 2, kExitNoServer = 3;

std::vector<double> parseList(const std::string& text, std::size_t n, const std::string& what) {
  std::vector<double> v;
  std::stringstream s(text);
  std::string item;
  while (std::getline(s, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      if (used != item.size()) throw std::invalid_argument(item);
    } catch (const std::exception&) {
      throw std::runtime_error(what + ": '" + item + "' is not a number");
    }
  }
  if (v.size() != n) throw std::runtime_error(what + ": expected " + std::to_string(n) + " comma-separated numbers, got '" + text + "'");
  return v;
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

void printStatusLine(const StateMsg& s, int steps_done) {
  std::printf("\rt %8.2f s | %-8s | step %3d/%-3d done %3d | %s | pelvis (%.3f, %.3f, %.3f) | COG (%.3f, %.3f, %.3f)   ",
              s.t_s, robot_mode::name(s.mode), s.step_index, s.steps_total, steps_done, s.support_phase ? "SSP" : "DSP",
              s.X_WPelvis.p.x(), s.X_WPelvis.p.y(), s.X_WPelvis.p.z(), s.p_WCogActual.x(), s.p_WCogActual.y(),
              s.p_WCogActual.z());
  std::fflush(stdout);
}

// Watches the server's liveliness: true (and says so once) when a server seen alive is gone.
struct ServerWatch {
  bool seen_alive = false;
  bool lost(Client& client) {
    const bool alive = client.serverAlive();
    seen_alive = seen_alive || alive;
    if (seen_alive && !alive) {
      std::fprintf(stderr, "\nwalk-cli: the server is gone: the liveliness of its writers lapsed (lease %.1f s)\n",
                   topics::kServerLease_s);
      return true;
    }
    return false;
  }
};

int sendAndReport(Client& client, Request request, double timeout_s) {
  const std::uint64_t seq = client.send(request);
  std::optional<Reply> reply;
  ServerWatch server;
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (seq != 0 && !reply && std::chrono::steady_clock::now() < end) {
    reply = client.waitReply(seq, 0.05);
    if (!reply && server.lost(client)) return kExitNoServer;
  }
  if (!reply) {
    std::fprintf(stderr, "walk-cli: no reply from robot within %.1f s\n", timeout_s);
    return kExitNoServer;
  }
  if (!reply->accepted) {
    std::fprintf(stderr, "walk-cli: rejected: %s\n", reply->reason.c_str());
    if (!reply->control_holder.empty()) std::fprintf(stderr, "walk-cli: control held by %s\n", reply->control_holder.c_str());
    return kExitRejected;
  }
  std::printf("accepted (%s, seq %llu)%s%s\n", requestKindName(reply->kind), static_cast<unsigned long long>(reply->seq),
              reply->control_holder.empty() ? "" : ", control held by ", reply->control_holder.c_str());
  return 0;
}

// Prints the live status line until the walk ends (completed, aborted, fell) or seconds pass.
int watch(Client& client, double seconds, bool until_walk_ends) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(seconds);
  int steps_done = 0;
  int rc = 0;
  bool saw_state = false;
  ServerWatch server;
  while (std::chrono::steady_clock::now() < end) {
    if (server.lost(client)) return kExitNoServer;
    for (const auto& f : client.takeFootstepStatus())
      if (f.status == footstep_status::kCompleted) ++steps_done;
    for (const auto& a : client.takeAlarms())
      std::printf("\nALARM %s %s: %s\n", alarm_kind::name(a.kind), a.source.c_str(), a.message.c_str());
    for (const auto& w : client.takeWalkingStatus()) {
      std::printf("\n%s (plan %llu, %d/%d steps%s%s)%s%s\n", walking_status::name(w.status),
                  static_cast<unsigned long long>(w.plan_id), w.steps_completed, w.steps_total,
                  w.replan_latency_s > 0 ? ", plan ready after " : "",
                  w.replan_latency_s > 0 ? (std::to_string(w.replan_latency_s * 1e3) + " ms").c_str() : "",
                  w.detail.empty() ? "" : ": ", w.detail.c_str());
      if (until_walk_ends && (w.status == walking_status::kCompleted || w.status == walking_status::kAborted)) return rc;
      if (w.status == walking_status::kFell) return kExitRejected;
    }
    if (auto s = client.latestState(0.05)) {
      saw_state = true;
      printStatusLine(*s, steps_done);
    }
  }
  std::printf("\n");
  if (!saw_state) {
    std::fprintf(stderr, "walk-cli: no state from the robot within %.1f s\n", seconds);
    return kExitNoServer;
  }
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  ClientOptions options;
  std::string dds_config_file;
  double timeout_s = 5.0;
  CLI::App app{"walk-cli: command a walk-server over DDS"};
  app.require_subcommand(1);
  app.add_option("--robot", options.robot, "robot namespace")->capture_default_str();
  app.add_option("--domain", options.domain_id, "DDS domain id")->capture_default_str();
  app.add_option("--dds-config", dds_config_file, "Cyclone DDS XML file (default: embedded loopback)")->check(CLI::ExistingFile);
  app.add_option("--client-id", options.client_id, "client id (default client-<pid>-0)");
  app.add_option("--security", options.security_dir,
                 "DDS Security: an identity folder (commander or observer) made by walk-security (docs/SECURITY.md)")
      ->check(CLI::ExistingDirectory);
  app.add_option("--timeout", timeout_s, "seconds to wait for the server")->capture_default_str();

  auto* load = app.add_subcommand("load", "load a scenario by name, from a file, or reset the current one");
  std::string load_name, load_file;
  bool load_reset = false;
  load->add_option("name", load_name, "scenario name (scenarios/<name>.yaml)");
  load->add_option("--file", load_file, "scenario YAML file sent inline")->check(CLI::ExistingFile);
  load->add_flag("--reset", load_reset, "reset the current scenario");

  auto* route = app.add_subcommand("route", "walk through waypoints x,y,yaw (the server plans the footsteps)");
  std::vector<std::string> waypoints;
  double step_length = 0.0;
  bool route_queue = false, route_watch = false;
  route->add_option("waypoints", waypoints, "x,y,yaw [m, m, rad]")->required();
  route->add_option("--step-length", step_length, "step length [m] (0: the robot's default)");
  route->add_flag("--queue", route_queue, "queue after the current walk instead of replacing it");
  route->add_flag("--watch", route_watch, "watch until the walk ends");

  auto* steps = app.add_subcommand("steps", "send a footstep plan file (docs/FOOTSTEP_PLAN.md format)");
  std::string steps_file;
  bool steps_queue = false, steps_watch = false;
  steps->add_option("file", steps_file, "footstep plan YAML")->required()->check(CLI::ExistingFile);
  steps->add_flag("--queue", steps_queue, "queue after the current walk");
  steps->add_flag("--watch", steps_watch, "watch until the walk ends");

  auto* terrain = app.add_subcommand("terrain", "add, move or remove a terrain object");
  std::string t_action, t_id, t_type = "box", t_center = "0,0,0", t_size = "0.1,0.1,0.1", t_delta = "0,0,0";
  double t_yaw = 0.0, t_delta_yaw = 0.0;
  terrain->add_option("action", t_action, "add | move | remove")->required()->check(CLI::IsMember({"add", "move", "remove"}));
  terrain->add_option("id", t_id, "object id")->required();
  terrain->add_option("--type", t_type, "box | overhead")->check(CLI::IsMember({"box", "overhead"}));
  terrain->add_option("--center", t_center, "box centre x,y,z [m]");
  terrain->add_option("--size", t_size, "box size x,y,z [m]");
  terrain->add_option("--yaw", t_yaw, "yaw [rad]");
  terrain->add_option("--delta", t_delta, "move: translation x,y,z [m]");
  terrain->add_option("--delta-yaw", t_delta_yaw, "move: rotation [rad]");

  auto* pause = app.add_subcommand("pause", "stop at the next double support");
  auto* resume = app.add_subcommand("resume", "continue a paused walk");
  auto* abort = app.add_subcommand("abort", "finish the step, stop in double support, clear the queue");
  auto* release = app.add_subcommand("release", "release control");
  auto* status = app.add_subcommand("status", "print the robot's state once");
  auto* watch_cmd = app.add_subcommand("watch", "live status line");
  double watch_seconds = 10.0;
  watch_cmd->add_option("--seconds", watch_seconds, "how long")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  if (!dds_config_file.empty()) options.dds_config = "file://" + dds_config_file;

  try {
    Client client(options);
    if (!client.waitForServer(timeout_s)) {
      std::fprintf(stderr, "walk-cli: no walk-server for robot '%s' on DDS domain %u answered within %.1f s\n",
                   options.robot.c_str(), options.domain_id, timeout_s);
      return kExitNoServer;
    }
    if (*load) {
      LoadScenarioRequest r;
      r.reset = load_reset;
      if (!load_file.empty()) r.yaml = readFile(load_file);
      else r.name = load_name;
      return sendAndReport(client, r, timeout_s);
    }
    if (*route) {
      RouteRequest r;
      for (const auto& w : waypoints) {
        const auto v = parseList(w, 3, "waypoint");
        r.waypoints.push_back({v[0], v[1], v[2]});
      }
      r.step_length_m = step_length;
      r.execution_mode = route_queue ? execution_mode::kQueue : execution_mode::kOverride;
      const int rc = sendAndReport(client, r, timeout_s);
      return rc == 0 && route_watch ? watch(client, 600.0, true) : rc;
    }
    if (*steps) {
      const walk::gait::FootstepPlan plan = walk::gait::loadFootstepPlan(steps_file);
      FootstepRequest r;
      r.execution_mode = steps_queue ? execution_mode::kQueue : execution_mode::kOverride;
      r.default_transfer_time_s = plan.defaults.dsp_time_s;
      r.default_swing_time_s = plan.defaults.step_time_s - plan.defaults.dsp_time_s;
      r.final_transfer_time_s = plan.defaults.final_dsp_s;
      for (std::size_t i = 0; i < plan.steps.size(); ++i) {
        const auto& s = plan.steps[i];
        Footstep f;
        f.side = s.side == walk::Side::Left ? robot_side::kLeft : robot_side::kRight;
        f.p_WSole = {s.placement.x_m, s.placement.y_m, s.placement.z_m};
        f.quat_WSole_xyzw = {0, 0, std::sin(0.5 * s.placement.yaw_rad), std::cos(0.5 * s.placement.yaw_rad)};
        const auto timing = plan.timing(i);
        f.swing_height_m = timing.swing_height_m;
        f.transfer_time_s = timing.dsp_time_s;
        f.swing_time_s = timing.step_time_s - timing.dsp_time_s;
        if (s.cog_height_m) {
          f.has_cog_height = true;
          f.cog_height_m = *s.cog_height_m;
        }
        r.steps.push_back(f);
      }
      const int rc = sendAndReport(client, r, timeout_s);
      return rc == 0 && steps_watch ? watch(client, 600.0, true) : rc;
    }
    if (*terrain) {
      TerrainEditRequest r;
      r.object_id = t_id;
      r.action = t_action == "add" ? terrain_action::kAdd : t_action == "move" ? terrain_action::kMove : terrain_action::kRemove;
      r.object_type = t_type == "overhead" ? terrain_type::kOverhead : terrain_type::kBox;
      const auto c = parseList(t_center, 3, "--center"), s = parseList(t_size, 3, "--size"), d = parseList(t_delta, 3, "--delta");
      r.center_m = {c[0], c[1], c[2]};
      r.size_m = {s[0], s[1], s[2]};
      r.delta_m = {d[0], d[1], d[2]};
      r.yaw_rad = t_yaw;
      r.delta_yaw_rad = t_delta_yaw;
      return sendAndReport(client, r, timeout_s);
    }
    if (*pause) return sendAndReport(client, CommandRequest{{}, command::kPause}, timeout_s);
    if (*resume) return sendAndReport(client, CommandRequest{{}, command::kResume}, timeout_s);
    if (*abort) return sendAndReport(client, CommandRequest{{}, command::kAbort}, timeout_s);
    if (*release) return sendAndReport(client, CommandRequest{{}, command::kReleaseControl}, timeout_s);
    if (*status) {
      auto s = client.latestState(timeout_s);
      if (!s) {
        std::fprintf(stderr, "walk-cli: no state from robot '%s' within %.1f s\n", options.robot.c_str(), timeout_s);
        return kExitNoServer;
      }
      printStatusLine(*s, 0);
      std::printf("\n");
      if (auto info = client.scenario(0.5))
        std::printf("scenario '%s' (model %s, revision %llu)\n", info->name.c_str(), info->model.c_str(),
                    static_cast<unsigned long long>(info->revision));
      return 0;
    }
    if (*watch_cmd) return watch(client, watch_seconds, false);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walk-cli: %s\n", e.what());
    return 1;
  }
  return 1;
}
