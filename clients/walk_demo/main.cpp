// walk-demo [--out DIR] [--realtime]: the server demo. Starts its own walk-server (child process,
// loopback, unique robot name and domain), then over DDS: loads the small robot's stairs (scenario
// small_stairs: 3 treads of 3 cm up and 3 down), sends a route across them (the server plans the
// footsteps over the terrain with the RoutePlanner), and once it is down the stairs puts a 1.5 cm
// block where the route ends (a terrain edit that touches the remaining path: the server re-plans
// the rest of the route from the current state and the robot steps down onto the block). Prints a
// summary and where the plot is; exits 1 when the robot falls, a plan fails or the feet end more
// than 5 cm from the goal.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>
#include <unistd.h>

#include "walk/server/client.hpp"
#include "walk/server/dds_domain.hpp"
#include "walk/server/scenario_client.hpp"
#include "walk/server/server_process.hpp"

using namespace walk;
using namespace walk::server;
namespace fs = std::filesystem;

namespace {

double now_s() { return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count(); }

struct Log {
  ScenarioOverDds rec;
  int steps = 0;
  std::vector<double> latencies_ms;
  bool fell = false;
  std::vector<WalkingStatusMsg> seen;
  std::optional<StateMsg> last;
  void poll(Client& c) {
    for (auto& w : c.takeWalkingStatus()) {
      std::printf("  [t = %6.2f s] walking status: %-9s %s\n", w.t_s, walking_status::name(w.status), w.detail.c_str());
      if (w.status == walking_status::kStarted) latencies_ms.push_back(1e3 * w.replan_latency_s);
      if (w.status == walking_status::kFell) fell = true;
      seen.push_back(std::move(w));
    }
    for (const auto& f : c.takeFootstepStatus()) steps += f.status == footstep_status::kCompleted;
    if (auto s = c.latestState(0.02)) {
      last = *s;
      rec.t_s.push_back(s->t_s);
      rec.cog_planned.push_back(s->p_WCogPlanned);
      rec.cog_actual.push_back(s->p_WCogActual);
      rec.zmp_ref.push_back(s->p_WZmpRef);
      rec.zmp_measured.push_back(s->zmp_measured_valid ? s->p_WZmpMeasured : Eigen::Vector3d::Constant(NAN));
    }
  }
  bool saw(std::uint8_t st, std::size_t from = 0) const {
    for (std::size_t i = from; i < seen.size(); ++i)
      if (seen[i].status == st) return true;
    return false;
  }
};

bool accepted(const std::optional<Reply>& r, const char* what) {
  if (!r) {
    std::fprintf(stderr, "walk-demo: no reply to %s\n", what);
    return false;
  }
  if (!r->accepted) std::fprintf(stderr, "walk-demo: %s rejected: %s\n", what, r->reason.c_str());
  return r->accepted;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out_dir = "walk-demo-out", server_exe;
  bool realtime = false;
  CLI::App app{"walk-demo: walk the small robot over DDS, change the terrain mid-walk, walk around it"};
  app.add_option("--out", out_dir, "folder of the plot")->capture_default_str();
  app.add_option("--server", server_exe, "walk-server executable (default: the one built with this tree)");
  app.add_flag("--realtime", realtime, "run the server on the wall clock (default: lockstep, as fast as possible)");
  CLI11_PARSE(app, argc, argv);
  if (server_exe.empty()) server_exe = defaultServerExecutable(argv[0]);
  const std::string robot = uniqueRobotName("demo");
  const std::uint32_t domain = 1 + static_cast<std::uint32_t>(getpid() % 200);
  std::printf("walk-demo: starting walk-server (robot '%s', small model, DDS domain %u on loopback, %s clock)\n",
              robot.c_str(), domain, realtime ? "real-time" : "lockstep");
  std::fflush(stdout);
  ServerProcess proc(server_exe, {"--robot", robot, "--domain", std::to_string(domain), "--model", "small", "--clock",
                                  realtime ? "realtime" : "lockstep"});
  ClientOptions co;
  co.robot = robot;
  co.domain_id = domain;
  co.client_id = "walk-demo";
  Client client(co);
  if (!client.waitForServer(30.0)) {
    std::fprintf(stderr, "walk-demo: the server did not come up within 30 s\n");
    return 3;
  }
  Log log;
  const double t0 = now_s();
  auto waitFor = [&](auto pred, double timeout_s) {
    const double end = now_s() + timeout_s;
    while (now_s() < end && !log.fell) {
      log.poll(client);
      if (pred()) return true;
    }
    return pred();
  };

  std::printf("1. load the stairs (scenario small_stairs: 3 treads of 3 cm up, 3 down)\n");
  LoadScenarioRequest load;
  load.name = "small_stairs";
  if (!accepted(client.request(load, 30.0), "load")) return 2;
  const Eigen::Vector2d goal(1.05, 0.0);
  std::printf("2. route over the stairs to (%.2f, %.2f): the server plans the footsteps over the terrain\n", goal.x(), goal.y());
  RouteRequest route;
  route.waypoints = {{goal.x(), goal.y(), 0.0}};
  if (!accepted(client.request(route, 30.0), "route")) return 2;
  // Down the stairs: both soles on the ground beyond the last tread (x > 0.765).
  waitFor([&] {
    return log.last && log.last->X_WSole[0].p.x() > 0.77 && log.last->X_WSole[1].p.x() > 0.77 &&
           log.last->X_WSole[0].p.z() < 0.005 && log.last->X_WSole[1].p.z() < 0.005;
  }, 60.0);

  std::printf("3. a 1.5 cm block appears where the route ends, x = 0.97 .. 1.13 (terrain edit while walking)\n");
  TerrainEditRequest add;
  add.object_id = "block";
  add.center_m = {1.05, 0.0, 0.0075};
  add.size_m = {0.16, 0.30, 0.015};
  if (!accepted(client.request(add, 30.0), "terrain edit")) return 2;
  const std::size_t mark = log.seen.size();
  auto ended = [&] {
    return log.saw(walking_status::kCompleted, mark) || log.saw(walking_status::kFailed, mark) ||
           log.saw(walking_status::kAborted, mark);
  };
  waitFor(ended, 120.0);
  const bool replanned = log.saw(walking_status::kReplanned, mark);
  // Settle, then measure the feet.
  std::optional<StateMsg> s;
  const double t_end = log.seen.empty() ? 0.0 : log.seen.back().t_s;
  do {
    s = client.latestState(5.0);
    if (s && s->mode == robot_mode::kFallen) log.fell = true;
  } while (s && s->t_s < t_end + 1.0);
  const double wall = now_s() - t0;
  proc.stop();

  const fs::path plot = fs::path(out_dir) / "walk_demo.png";
  fs::create_directories(out_dir);
  log.rec.name = "walk-demo";
  try {
    writeScenarioPlot(log.rec, plot.string());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "walk-demo: plot: %s\n", e.what());
  }
  std::printf("\nsummary\n");
  std::printf("  steps completed        %d\n", log.steps);
  std::printf("  re-planned on the edit %s\n", replanned ? "yes" : "NO");
  std::printf("  fell                   %s\n", log.fell ? "YES" : "no");
  double goal_error = 1e9;
  if (s) {
    const Eigen::Vector3d mid = 0.5 * (s->X_WSole[0].p + s->X_WSole[1].p);
    goal_error = (mid.head<2>() - goal).norm();
    std::printf("  final feet middle      (%.3f, %.3f, %.3f) m, %.3f m from the goal, sim time %.2f s\n", mid.x(), mid.y(),
                mid.z(), goal_error, s->t_s);
  }
  for (double l : log.latencies_ms) std::printf("  plan latency           %.2f ms (request arrival -> plan ready)\n", l);
  std::printf("  wall time              %.1f s\n", wall);
  std::printf("  plot                   %s\n", fs::absolute(plot).c_str());
  const bool ok = !log.fell && replanned && log.saw(walking_status::kCompleted, mark) && goal_error < 0.05;
  std::printf("walk-demo: %s\n", ok ? "done" : "FAILED");
  return ok ? 0 : 1;
}
