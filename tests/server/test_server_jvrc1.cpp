// walk-server --model <path to a URDF>: JVRC-1 (<repo root>/../shared/robots/jvrc_description,
// BSD-2; not part of this repository), unedited and with no profile, walks a footstep request over
// DDS on loopback (lockstep server). The request leaves timing and COG height to the server, so
// they are the defaults derived from JVRC-1's leg (walk::derivedWalkDefaults). Skipped with a
// message naming the path when the shared robots are absent.
#include <gtest/gtest.h>

#include <filesystem>

#include "server_test_helpers.hpp"
#include "walk/server/session.hpp"

namespace walk::server::test {
namespace {

TEST(ServerJvrc1, WalksAFootstepRequestWithTheDerivedDefaults) {
  const std::string urdf = std::string(WALK_SOURCE_DIR) + "/../shared/robots/jvrc_description/urdf/jvrc1.urdf";
  if (!std::filesystem::exists(urdf)) GTEST_SKIP() << "JVRC-1 not found at " << urdf << " (<repo root>/../shared/robots)";
  ServerOptions options = testServerOptions("jvrc1");
  options.session.model = urdf;
  Server server(options);
  server.start();
  {
    auto client = connect(options, "jvrc1_test");
    const auto s0 = client->latestState(10.0);
    ASSERT_TRUE(s0);
    const Eigen::Vector2d left = s0->X_WSole[0].p.head<2>(), right = s0->X_WSole[1].p.head<2>();
    auto reply = client->request(straightSteps(left, right, 8, 0.1), 20.0);
    ASSERT_TRUE(reply);
    ASSERT_TRUE(reply->accepted) << reply->reason;
    WalkWatch watch;
    ASSERT_TRUE(watch.until(*client, [&] { return watch.ended(); }, 240.0)) << watch.describe();
    EXPECT_TRUE(watch.saw(walking_status::kCompleted)) << watch.describe();
    EXPECT_FALSE(watch.saw(walking_status::kFell)) << watch.describe();
    const auto s = client->latestState(5.0);
    ASSERT_TRUE(s);
    const Eigen::Vector2d middle = 0.5 * (s->X_WSole[0].p + s->X_WSole[1].p).head<2>();
    const Eigen::Vector2d goal = 0.5 * (left + right) + Eigen::Vector2d(0.7, 0.0);
    std::printf("JVRC-1 over DDS: feet middle (%.4f, %.4f) m, goal (%.4f, %.4f) m\n", middle.x(), middle.y(), goal.x(), goal.y());
    EXPECT_LT((middle - goal).norm(), 0.05);
  }
  server.stop();
}

}  // namespace
}  // namespace walk::server::test
