// walk-route-example: a program of your own that commands a walk-server through the client
// library humanoid_walk::client (docs/CLIENT.md). It connects, prints alarms and walk events as
// they arrive, walks a route and reports where the robot ended.
//   walk-server --model small --clock lockstep &
//   walk-route-example [--robot walker] [--domain 0] [--timeout 120] [x,y,yaw ...]
// Exit codes: 0 the walk completed, 1 bad usage, 2 refused or the walk did not complete, 3 timeout.
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "walk/client/walk_client.hpp"

namespace {

bool parseWaypoint(const std::string& text, walk::client::Waypoint& w) {
  return std::sscanf(text.c_str(), "%lf,%lf,%lf", &w.x_m, &w.y_m, &w.yaw_rad) == 3;
}

}  // namespace

int main(int argc, char** argv) {
  walk::client::Options options;
  double timeout_s = 120.0;
  std::vector<walk::client::Waypoint> route;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if ((a == "--robot" || a == "--domain" || a == "--timeout") && i + 1 < argc) {
      const std::string v = argv[++i];
      if (a == "--robot") options.robot = v;
      else if (a == "--domain") options.domain_id = static_cast<std::uint32_t>(std::stoul(v));
      else timeout_s = std::stod(v);
    } else if (walk::client::Waypoint w; parseWaypoint(a, w)) {
      route.push_back(w);
    } else {
      std::fprintf(stderr, "usage: %s [--robot NAME] [--domain ID] [--timeout S] [x,y,yaw ...]\n", argv[0]);
      return 1;
    }
  }
  if (route.empty()) route = {{0.3, 0.0, 0.0}, {0.3, 0.2, 1.57}};

  try {
    walk::client::Client robot(options);
    robot.onAlarm([](const walk::client::Alarm& a) {
      std::printf("alarm %s from %s: %s\n", walk::client::name(a.kind), a.source.c_str(), a.message.c_str());
    });
    robot.onWalkEvent([](const walk::client::WalkEvent& e) {
      std::printf("t %.2f s: plan %llu %s (%d/%d steps)\n", e.t_s, static_cast<unsigned long long>(e.plan_id),
                  walk::client::name(e.status), e.steps_completed, e.steps_total);
    });
    int steps_landed = 0;
    robot.onStepEvent([&](const walk::client::StepEvent& e) { steps_landed += e.completed; });

    const walk::client::State start = robot.state();
    std::printf("robot '%s': %zu joints, pelvis at (%.3f, %.3f, %.3f) m\n", options.robot.c_str(),
                static_cast<std::size_t>(start.q.size()), start.p_WPelvis.x(), start.p_WPelvis.y(), start.p_WPelvis.z());
    robot.route(route);
    const walk::client::WalkResult r = robot.waitForWalk(timeout_s);
    const walk::client::State end = robot.state();
    const Eigen::Vector3d feet = 0.5 * (end.p_WSole[0] + end.p_WSole[1]);
    std::printf("walk %s after %d landed steps; feet at (%.3f, %.3f) m, goal (%.3f, %.3f) m\n", walk::client::name(r.end),
                steps_landed, feet.x(), feet.y(), route.back().x_m, route.back().y_m);
    if (r.end == walk::client::WalkEnd::timed_out) return 3;
    return r.completed() ? 0 : 2;
  } catch (const walk::client::RequestRejected& e) {
    std::fprintf(stderr, "refused: %s\n", e.reason().c_str());
    return 2;
  } catch (const walk::client::Timeout& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
