// Built against the installed package: loads the installed small robot with the engine
// (humanoid_walk::engine), then walks it over a route on a running walk-server with the client
// library (humanoid_walk::client) and checks that the feet end near the route's goal.
//   consumer --robot NAME --domain ID
#include <cmath>
#include <cstdio>
#include <string>

#include "walk/client/walk_client.hpp"
#include "walk/model/urdf_loader.hpp"

int main(int argc, char** argv) {
  walk::client::Options options;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string a = argv[i];
    if (a == "--robot") options.robot = argv[i + 1];
    else if (a == "--domain") options.domain_id = static_cast<std::uint32_t>(std::stoul(argv[i + 1]));
  }
  try {
    const walk::Model model = walk::loadUrdf(std::string(HUMANOID_WALK_DATA_DIR) + "/meshes/small/small.urdf");
    std::printf("engine: model '%s' with %d joints from %s\n", model.name.c_str(), model.nq(), HUMANOID_WALK_DATA_DIR);

    walk::client::Client robot(options);
    const walk::client::State start = robot.state();
    if (static_cast<int>(start.q.size()) != model.nq()) {
      std::fprintf(stderr, "the server's state has %d joints, the model %d\n", static_cast<int>(start.q.size()), model.nq());
      return 1;
    }
    // A refused request carries the server's reason.
    try {
      robot.loadScenario("no_such_scenario");
      std::fprintf(stderr, "loading an unknown scenario was accepted\n");
      return 1;
    } catch (const walk::client::RequestRejected& e) {
      std::printf("refused as expected: %s\n", e.reason().c_str());
    }
    const walk::client::Waypoint goal{0.4, 0.0, 0.0};
    robot.route({goal});
    const walk::client::WalkResult r = robot.waitForWalk(300.0);
    const walk::client::State end = robot.state();
    const Eigen::Vector3d feet = 0.5 * (end.p_WSole[0] + end.p_WSole[1]);
    const double miss_m = std::hypot(feet.x() - goal.x_m, feet.y() - goal.y_m);
    std::printf("client: walk %s (%d/%d steps), feet at (%.3f, %.3f) m, %.3f m from the goal\n",
                walk::client::name(r.end), r.event.steps_completed, r.event.steps_total, feet.x(), feet.y(), miss_m);
    return r.completed() && miss_m < 0.05 ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: %s\n", e.what());
    return 1;
  }
}
