// Frame bit counts (47 + 8 n + stuff bits) and the bus-load check of a configuration.
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "can_rig.hpp"
#include "walk/can/bus_load.hpp"
#include "walk/can/canopen.hpp"
#include "walk/can/frame.hpp"

namespace walk::can {
namespace {

TEST(FrameBits, WorstCaseBoundsFromTheFormula) {
  EXPECT_EQ(worstCaseFrameBits(0), 47 + 8);          // SYNC: 55 bits = 55 us at 1 Mbit/s
  EXPECT_EQ(worstCaseFrameBits(8), 47 + 64 + 24);    // 135 bits
  EXPECT_EQ(unstuffedFrameBits(makeFrame(0x181, {1, 2, 3, 4, 5, 6, 7, 8})), 111);
}

TEST(FrameBits, ExactCountOfKnownFrames) {
  // SYNC 0x080: SOF 0, id 00010000000 -> runs of zeros get stuffed; the exact count is between
  // 47 and the bound, and stuffing is deterministic.
  const CanFrame sync = makeFrame(canopen::kSyncId, nullptr, 0);
  EXPECT_GE(frameBits(sync), 47);
  EXPECT_LE(frameBits(sync), worstCaseFrameBits(0));
  // All-zero data stuffs a bit every 4 after the first 5: many stuff bits.
  const CanFrame zeros = makeFrame(0x000, {0, 0, 0, 0, 0, 0, 0, 0});
  EXPECT_GE(stuffBits(zeros), 16);
  EXPECT_LE(frameBits(zeros), worstCaseFrameBits(8));
  // Alternating bits need no stuffing in the data.
  const CanFrame alt = makeFrame(0x555, {0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55, 0x55});
  EXPECT_LE(stuffBits(alt), 3);
}

TEST(FrameBits, ExactNeverExceedsTheBound) {
  std::mt19937 rng(7);
  for (int i = 0; i < 5000; ++i) {
    std::uint8_t d[8];
    const int n = static_cast<int>(rng() % 9);
    for (auto& b : d) b = static_cast<std::uint8_t>(rng() & (rng() % 2 ? 0xFF : 0x00));
    const CanFrame f = makeFrame(rng() % 0x800, d, n);
    ASSERT_GE(frameBits(f), 47 + 8 * n);
    ASSERT_LE(frameBits(f), worstCaseFrameBits(n)) << "id " << f.can_id << " n " << n;
  }
}

TEST(FrameBits, RejectsBadFrames) {
  EXPECT_THROW(makeFrame(0x800, nullptr, 0), std::invalid_argument);
  std::uint8_t d[9] = {};
  EXPECT_THROW(makeFrame(0x100, d, 9), std::invalid_argument);
}

TEST(BusLoad, TwelveLegJointsAt200HzOnOneBusAreAccepted) {
  const CanConfig c = uniformConfig(12, 200.0, 1e6);
  std::vector<BusLoad> loads;
  ASSERT_NO_THROW(loads = checkBusLoads(c));
  std::printf("%s\n", loads[0].describe().c_str());
  // 200 x (55 + 12 x 2 x 135) + 12 x 20 x 65 + 12 x 10 x 95 + 200 x 135 = 714,000 bit/s
  EXPECT_NEAR(loads[0].bits_per_s, 200.0 * (55 + 12 * 2 * 135) + 12 * 20 * 65 + 12 * 10 * 95 + 200 * 135, 1e-6);
  EXPECT_LT(loads[0].load, 0.8);
  EXPECT_GT(loads[0].load, 0.6);
}

TEST(BusLoad, FiftyJointsAt1kHzOnOneBusAreRefusedWithTheNumbers) {
  const CanConfig c = uniformConfig(50, 1000.0, 1e6);
  try {
    checkBusLoads(c);
    FAIL() << "50 joints at 1 kHz were accepted";
  } catch (const std::invalid_argument& e) {
    const std::string msg = e.what();
    std::printf("%s\n", msg.c_str());
    EXPECT_NE(msg.find("50 joints at 1000 Hz"), std::string::npos);
    EXPECT_NE(msg.find("80%"), std::string::npos);
    EXPECT_NE(msg.find("bit/s"), std::string::npos);
  }
}

TEST(BusLoad, TheSmallRobotConfigurationFits) {
  const CanConfig c = test::smallConfig();
  for (const BusLoad& l : checkBusLoads(c)) {
    std::printf("%s\n", l.describe().c_str());
    EXPECT_LT(l.load, c.max_bus_load);
  }
}

// The adult robot (50 joints): six buses at 200 Hz, every one under 80 %; its whole model is
// covered (resolveJoints with require_all). Waist + both arms (14 joints) on one bus is refused.
TEST(BusLoad, TheAdultRobotConfigurationOnSixBusesFits) {
  static const Model adult = loadUrdf(robotUrdfPath("adult"));
  CanConfig c = loadCanConfig(test::configPath("adult"));
  resolveJoints(c, adult, true);
  EXPECT_EQ(c.numJoints(), adult.nq());
  EXPECT_EQ(c.buses.size(), 6u);
  for (const BusLoad& l : checkBusLoads(c)) {
    std::printf("%s\n", l.describe().c_str());
    EXPECT_LT(l.load, c.max_bus_load) << l.bus;
  }
  // The legs' motors: stall torque at the joint above the URDF's effort limit.
  for (const JointCanConfig& j : c.buses[0].joints) {
    const double effort = adult.bodies[static_cast<std::size_t>(Model::bodyOfQ(j.q_index))].limits.effort_max_Nm;
    EXPECT_GT(j.motor.ratedTorqueNm(), effort) << j.joint;
  }
  CanConfig merged = c;
  BusConfig& upper = merged.buses[2];
  for (const JointCanConfig& j : merged.buses[3].joints) {
    upper.joints.push_back(j);
    upper.joints.back().node = static_cast<int>(upper.joints.size());
  }
  merged.buses.erase(merged.buses.begin() + 3);
  try {
    checkBusLoads(merged);
    FAIL() << "14 joints at 200 Hz on one bus were accepted";
  } catch (const std::invalid_argument& e) {
    std::printf("%s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("torso_left_arm: 14 joints at 200 Hz"), std::string::npos) << e.what();
  }
}

TEST(CanConfigFile, ErrorsNameTheField) {
  auto msg = [](const std::string& yaml) {
    try {
      parseCanConfig(yaml);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(msg("buses: []").find("buses"), std::string::npos);
  EXPECT_NE(msg("mode: fast\nbuses: [{name: a, joints: [{joint: x, node: 1}]}]").find("mode"), std::string::npos);
  EXPECT_NE(msg("buses: [{name: a, joints: [{joint: x, node: 200}]}]").find("buses[0].joints[0].node"), std::string::npos);
  EXPECT_NE(msg("buses: [{name: a, joints: [{joint: x, node: 1}, {joint: y, node: 1}]}]").find("used twice"), std::string::npos);
  EXPECT_NE(msg("buses: [{name: a, joints: [{joint: x, node: 1, motor: {gear_ratio: -2}}]}]").find("gear_ratio"), std::string::npos);
  EXPECT_NE(msg("buses: [{name: a, joints: [{joint: x, node: 1, motor: {gears: 2}}]}]").find("unknown field"), std::string::npos);
  CanConfig c = parseCanConfig("buses: [{name: a, joints: [{joint: no_such_joint, node: 1}]}]");
  try {
    resolveJoints(c, test::smallModel());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_joint"), std::string::npos);
  }
}

}  // namespace
}  // namespace walk::can
