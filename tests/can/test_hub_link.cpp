// One hub for several buses and the link connection (hub_link.hpp): the frames of several buses
// in one packet, each bus still its own wire (arbitration, bus time), per-bus clients and link
// clients on the same bus, malformed link packets refused.
#include <cstddef>
#include <cstring>
#include <string>
#include <vector>

#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include "walk/can/hub_link.hpp"
#include "walk/can/user_space_bus.hpp"

namespace walk::can {
namespace {

struct TwoBusHub {
  TwoBusHub()
      : a0(BusHub::uniqueAddress("bus0")), a1(BusHub::uniqueAddress("bus1")), link(BusHub::uniqueAddress("link")),
        hub({{a0, 1e6, "bus0"}, {a1, 500e3, "bus1"}}, link) {}
  std::string a0, a1, link;
  BusHub hub;
};

// Receives on t (polling the hub in between) until `want` frames came or the polls run out.
std::vector<CanFrame> receiveN(BusHub& hub, CanTransport& t, std::size_t want, int polls = 300) {
  std::vector<CanFrame> out;
  CanFrame f;
  double ts;
  for (int i = 0; i < polls && out.size() < want; ++i) {
    while (t.receive(f, ts)) out.push_back(f);
    if (out.size() < want) hub.pollOnce(0.002);
  }
  return out;
}

TEST(HubLink, RecordFormatKeepsWholeSegmentsPerPacket) {
  std::vector<CanFrame> rec;
  int open = -1;
  for (int i = 0; i < 100; ++i) appendLinkRecord(rec, open, 0, 0, makeFrame(0x200, {static_cast<std::uint8_t>(i)}));
  appendLinkRecord(rec, open, 0, 1, makeFrame(0x080, {}));
  // 100 frames of bus 0: segments of 63 + 37, then bus 1's segment of 1.
  ASSERT_EQ(rec.size(), 1u + 63u + 1u + 37u + 1u + 1u);
  EXPECT_TRUE(isLinkHeader(rec[0]));
  EXPECT_EQ(linkHeaderCount(rec[0]), 63);
  EXPECT_EQ(linkHeaderCount(rec[64]), 37);
  EXPECT_EQ(linkHeaderBus(rec[102]), 1);
  EXPECT_EQ(linkPacketRecords(rec, 0), rec.size()) << "104 records fit one packet of 256";
  EXPECT_EQ(linkPacketRecords(rec, 0, 100), 64u) << "a packet ends at a segment boundary";
}

TEST(HubLink, SeveralBusesInOnePacketReachEachBusesClients) {
  TwoBusHub h;
  std::vector<std::unique_ptr<CanTransport>> link = openHubLink(h.link, {"bus0", "bus1"});
  UserSpaceTransport p0(h.a0), p1(h.a1);
  for (int i = 0; i < 10 && (h.hub.stats(0).clients < 2 || h.hub.stats(1).clients < 2); ++i) h.hub.pollOnce(0.005);
  ASSERT_EQ(h.hub.stats(0).clients, 2);
  ASSERT_EQ(h.hub.stats(1).clients, 2);
  const CanFrame r0 = makeFrame(0x201, {1, 2, 3, 4, 5, 6, 7, 8}), r1 = makeFrame(0x202, {9}), sync = makeFrame(0x080, {});
  ASSERT_EQ(link[0]->sendBatch(&r0, 1), 1);
  ASSERT_EQ(link[0]->sendBatch(&sync, 1), 1);
  ASSERT_EQ(link[1]->sendBatch(&r1, 1), 1);
  ASSERT_EQ(link[1]->sendBatch(&sync, 1), 1);
  auto& hl = static_cast<HubLinkTransport&>(*link[0]).link();
  EXPECT_EQ(hl.packetsSent(), 0u) << "staged until flushSends";
  link[1]->flushSends();
  EXPECT_EQ(hl.packetsSent(), 1u) << "both buses' frames in one packet";

  const std::vector<CanFrame> got0 = receiveN(h.hub, p0, 2), got1 = receiveN(h.hub, p1, 2);
  ASSERT_EQ(got0.size(), 2u);
  ASSERT_EQ(got1.size(), 2u);
  EXPECT_EQ(frameId(got0[0]), 0x201u) << "one controller's FIFO keeps its order: the RPDO before its SYNC";
  EXPECT_EQ(got0[0].data[7], 8);
  EXPECT_EQ(frameId(got0[1]), 0x080u);
  EXPECT_EQ(frameId(got1[0]), 0x202u);
  EXPECT_EQ(frameId(got1[1]), 0x080u);
  // Bus time: each bus at its own bit rate.
  EXPECT_EQ(h.hub.stats(0).bits, static_cast<std::uint64_t>(frameBits(r0) + frameBits(sync)));
  EXPECT_NEAR(h.hub.stats(0).busy_s, (frameBits(r0) + frameBits(sync)) / 1e6, 1e-12);
  EXPECT_NEAR(h.hub.stats(1).busy_s, (frameBits(r1) + frameBits(sync)) / 500e3, 1e-12);

  // Back: answers of both buses come in one packet, split by bus on the link side.
  p0.send(makeFrame(0x181, {0x11}));
  p1.send(makeFrame(0x182, {0x22}));
  usleep(2000);
  h.hub.pollOnce(0.01);
  CanFrame f;
  double ts = 0;
  bool have0 = false;
  for (int i = 0; i < 100 && !have0; ++i) {
    have0 = link[0]->receive(f, ts);
    if (!have0) h.hub.pollOnce(0.002);
  }
  ASSERT_TRUE(have0);
  EXPECT_EQ(frameId(f), 0x181u);
  EXPECT_GT(ts, 1e9) << "SO_TIMESTAMP (CLOCK_REALTIME)";
  const std::vector<CanFrame> back1 = receiveN(h.hub, *link[1], 1);
  ASSERT_EQ(back1.size(), 1u);
  EXPECT_EQ(frameId(back1[0]), 0x182u);
  EXPECT_EQ(back1[0].data[0], 0x22);
  EXPECT_FALSE(link[0]->receive(f, ts)) << "the link gets nothing of its own back";
}

TEST(HubLink, LinkAndPerBusControllersArbitrateOnOneWire) {
  TwoBusHub h;
  std::vector<std::unique_ptr<CanTransport>> link = openHubLink(h.link, {"bus0", "bus1"});
  UserSpaceTransport b(h.a0), rx(h.a0);
  for (int i = 0; i < 10 && h.hub.stats(0).clients < 3; ++i) h.hub.pollOnce(0.005);
  const CanFrame a_frames[2] = {makeFrame(0x600, {1}), makeFrame(0x200, {2})};
  ASSERT_EQ(link[0]->sendBatch(a_frames, 2), 2);
  link[0]->flushSends();
  b.send(makeFrame(0x080, {}));
  b.send(makeFrame(0x700, {3}));
  usleep(2000);
  h.hub.pollOnce(0.01);
  const std::vector<CanFrame> got = receiveN(h.hub, rx, 4);
  ASSERT_EQ(got.size(), 4u);
  // Heads 0x600 (link) and 0x080 (b): 0x080; then 0x600 vs 0x700; then 0x200 (the link's next) vs 0x700.
  EXPECT_EQ(frameId(got[0]), 0x080u);
  EXPECT_EQ(frameId(got[1]), 0x600u);
  EXPECT_EQ(frameId(got[2]), 0x200u);
  EXPECT_EQ(frameId(got[3]), 0x700u);
  EXPECT_EQ(h.hub.stats(1).frames, 0u) << "nothing on the other bus";
}

TEST(HubLink, MalformedLinkPacketsAreCountedAndDropped) {
  TwoBusHub h;
  UserSpaceTransport rx(h.a0);
  const int fd = socket(AF_UNIX, SOCK_SEQPACKET | SOCK_CLOEXEC, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un sa{};
  sa.sun_family = AF_UNIX;
  std::memcpy(sa.sun_path, h.link.data(), h.link.size());
  sa.sun_path[0] = '\0';
  ASSERT_EQ(connect(fd, reinterpret_cast<sockaddr*>(&sa), static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + h.link.size())), 0);
  h.hub.pollOnce(0.01);
  const CanFrame plain = makeFrame(0x123, {1});  // no segment header
  ASSERT_EQ(::send(fd, &plain, sizeof plain, 0), static_cast<ssize_t>(sizeof plain));
  CanFrame bad[2] = {linkHeader(7, 1), plain};  // bus 7 does not exist
  ASSERT_EQ(::send(fd, bad, sizeof bad, 0), static_cast<ssize_t>(sizeof bad));
  CanFrame shortseg[2] = {linkHeader(0, 5), plain};  // says 5 frames, has 1
  ASSERT_EQ(::send(fd, shortseg, sizeof shortseg, 0), static_cast<ssize_t>(sizeof shortseg));
  for (int i = 0; i < 20 && h.hub.stats(0).malformed < 3; ++i) h.hub.pollOnce(0.005);
  EXPECT_EQ(h.hub.stats(0).malformed, 3u);
  EXPECT_EQ(h.hub.stats(0).frames, 0u);
  CanFrame f;
  double ts;
  EXPECT_FALSE(rx.receive(f, ts));
  close(fd);
}

TEST(HubLink, ConnectingToNoHubNamesTheAddress) {
  try {
    openHubLink("@walk-can-no-such-link", {"a"});
    FAIL();
  } catch (const std::system_error& e) {
    EXPECT_NE(std::string(e.what()).find("@walk-can-no-such-link"), std::string::npos);
  }
}

}  // namespace
}  // namespace walk::can
