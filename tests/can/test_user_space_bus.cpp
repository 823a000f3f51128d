// The user-space CAN bus: frames between clients and between processes, identifier arbitration,
// bus-time accounting, filters, filesystem addresses; and the SocketCAN transport on this kernel.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "walk/can/socketcan_transport.hpp"
#include "walk/can/transport_probe.hpp"
#include "walk/can/user_space_bus.hpp"

namespace walk::can {
namespace {

bool receiveWithin(BusHub& hub, CanTransport& t, CanFrame& f, int polls = 200) {
  double ts;
  for (int i = 0; i < polls; ++i) {
    if (t.receive(f, ts)) return true;
    hub.pollOnce(0.002);
  }
  return t.receive(f, ts);
}

TEST(UserSpaceBus, DeliversToEveryOtherClientWithTimestamps) {
  BusHub hub(BusHub::uniqueAddress("deliver"));
  UserSpaceTransport a(hub.address()), b(hub.address()), c(hub.address());
  hub.pollOnce(0.01);  // accept
  ASSERT_EQ(a.send(makeFrame(0x123, {1, 2, 3})), SendResult::Sent);
  CanFrame f;
  ASSERT_TRUE(receiveWithin(hub, b, f));
  EXPECT_EQ(f.can_id, 0x123u);
  EXPECT_EQ(f.len, 3);
  EXPECT_EQ(f.data[2], 3);
  ASSERT_TRUE(receiveWithin(hub, c, f));
  double ts = 0;
  EXPECT_FALSE(a.receive(f, ts)) << "the sender does not get its own frame back";
  EXPECT_STREQ(a.kind(), "userspace");
}

TEST(UserSpaceBus, ArbitratesByIdentifierAcrossClientsAndKeepsEachClientsOrder) {
  BusHub hub(BusHub::uniqueAddress("arbitration"));
  UserSpaceTransport a(hub.address()), b(hub.address()), rx(hub.address());
  hub.pollOnce(0.01);
  // Both controllers have frames waiting when the wire is next free.
  a.send(makeFrame(0x600, {1}));
  a.send(makeFrame(0x200, {2}));
  b.send(makeFrame(0x080, {}));
  b.send(makeFrame(0x700, {3}));
  usleep(2000);
  hub.pollOnce(0.01);
  std::vector<std::uint32_t> order;
  CanFrame f;
  double ts;
  for (int i = 0; i < 50 && order.size() < 4; ++i) {
    while (rx.receive(f, ts)) order.push_back(frameId(f));
    hub.pollOnce(0.002);
  }
  // Heads 0x600 (a) and 0x080 (b): 0x080 wins; then 0x600 vs 0x700: 0x600; then 0x200 (a's next) vs 0x700.
  ASSERT_EQ(order.size(), 4u);
  EXPECT_EQ(order[0], 0x080u);
  EXPECT_EQ(order[1], 0x600u);
  EXPECT_EQ(order[2], 0x200u);
  EXPECT_EQ(order[3], 0x700u);
  const HubStats s = hub.stats();
  EXPECT_EQ(s.frames, 4u);
  const int bits = frameBits(makeFrame(0x600, {1})) + frameBits(makeFrame(0x200, {2})) + frameBits(makeFrame(0x080, {})) + frameBits(makeFrame(0x700, {3}));
  EXPECT_EQ(s.bits, static_cast<std::uint64_t>(bits));
  EXPECT_NEAR(s.busy_s, bits / 1e6, 1e-12);
  EXPECT_EQ(s.clients, 3);
}

TEST(UserSpaceBus, ReceiveFiltersHaveCanRawFilterSemantics) {
  BusHub hub(BusHub::uniqueAddress("filter"));
  UserSpaceTransport tx(hub.address()), rx(hub.address());
  rx.setFilters({{0x180, 0x780}});  // TPDO1 of any node
  hub.pollOnce(0.01);
  tx.send(makeFrame(0x605, {1}));
  tx.send(makeFrame(0x185, {2}));
  CanFrame f;
  ASSERT_TRUE(receiveWithin(hub, rx, f));
  EXPECT_EQ(f.can_id, 0x185u);
  EXPECT_EQ(rx.stats().filtered_out, 1u);
}

TEST(UserSpaceBus, FilesystemSocketInATempDirAndAnotherProcess) {
  const std::filesystem::path dir = std::filesystem::temp_directory_path() / ("walk_can_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "bus0.sock").string();
  {
    BusHub hub(path);
    EXPECT_TRUE(std::filesystem::exists(path));
    UserSpaceTransport parent(path);
    const pid_t child = fork();
    if (child == 0) {
      // The other process: answer one frame with identifier + 1, then exit.
      int rc = 1;
      try {
        UserSpaceTransport t(path);
        CanFrame f;
        double ts;
        for (int i = 0; i < 2000; ++i) {
          if (t.receive(f, ts)) {
            f.can_id += 1;
            rc = t.send(f) == SendResult::Sent ? 0 : 2;
            usleep(20000);
            break;
          }
          t.waitReadable(0.002);
        }
      } catch (...) {
        rc = 3;
      }
      _exit(rc);
    }
    ASSERT_GT(child, 0);
    for (int i = 0; i < 100 && hub.stats().clients < 2; ++i) hub.pollOnce(0.005);
    parent.send(makeFrame(0x300, {0xAB}));
    CanFrame f;
    ASSERT_TRUE(receiveWithin(hub, parent, f, 1000));
    EXPECT_EQ(f.can_id, 0x301u);
    EXPECT_EQ(f.data[0], 0xAB);
    int status = 0;
    for (int i = 0; i < 500 && waitpid(child, &status, WNOHANG) == 0; ++i) hub.pollOnce(0.002);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  EXPECT_FALSE(std::filesystem::exists(path)) << "the hub removes its socket file";
  std::filesystem::remove_all(dir);
}

TEST(UserSpaceBus, ConnectingToNoHubNamesTheAddress) {
  try {
    UserSpaceTransport t("@walk-can-no-such-hub");
    FAIL();
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("@walk-can-no-such-hub"), std::string::npos);
  }
}

// SocketCAN needs a kernel with CAN and an interface (vcan0 by default, WALK_TEST_CAN_IFACE).
std::string testInterface() {
  const char* e = std::getenv("WALK_TEST_CAN_IFACE");
  return e ? e : "vcan0";
}

TEST(SocketCan, WithoutKernelCanTheProbeChoosesTheUserSpaceBus) {
  std::string why;
  if (SocketCanTransport::available(testInterface(), &why)) GTEST_SKIP() << "this kernel has CAN and " << testInterface() << ": the fallback is not exercised";
  EXPECT_THROW(SocketCanTransport t(testInterface()), std::system_error);
  BusHub hub(BusHub::uniqueAddress("probe"));
  TransportChoice c = openTransport(testInterface(), hub.address(), "bus0");
  EXPECT_STREQ(c.transport->kind(), "userspace");
  EXPECT_NE(c.reason.find("SocketCAN not used"), std::string::npos) << c.reason;
  std::printf("probe: %s\n", c.reason.c_str());
}

TEST(SocketCan, RawSocketFiltersTimestampsAndOwnMessages) {
  std::string why;
  if (!SocketCanTransport::available(testInterface(), &why)) GTEST_SKIP() << "no kernel CAN here (" << why << "); needs " << testInterface();
  SocketCanTransport a(testInterface()), b(testInterface());
  b.setFilters({{0x123, 0x7FF}});
  ASSERT_EQ(a.send(makeFrame(0x100, {1})), SendResult::Sent);
  ASSERT_EQ(a.send(makeFrame(0x123, {2})), SendResult::Sent);
  CanFrame f;
  double ts = 0;
  ASSERT_TRUE(b.waitReadable(1.0));
  ASSERT_TRUE(b.receive(f, ts));
  EXPECT_EQ(f.can_id, 0x123u);
  EXPECT_GT(ts, 1e9) << "SO_TIMESTAMP gives wall-clock seconds";
  for (int i = 0; i < 10 && !a.txIdle(); ++i) {
    a.waitReadable(0.1);
    a.receive(f, ts);
  }
  EXPECT_TRUE(a.txIdle()) << "own messages confirm the transmission";
  EXPECT_EQ(a.busState(), BusState::ErrorActive);
}

}  // namespace
}  // namespace walk::can
