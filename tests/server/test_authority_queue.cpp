// One commanding client at a time, and the SPSC queue between the threads.
#include <gtest/gtest.h>

#include <thread>

#include "walk/server/control_authority.hpp"
#include "walk/server/spsc_queue.hpp"

namespace walk::server {
namespace {

// Identities: the participant of the sending writer and the writer.
const WriterIdentity kAlice{100, 11, ""}, kAliceRoute{100, 12, ""}, kBob{200, 22, ""}, kMallory{300, 33, ""};

TEST(ControlAuthority, FirstCommanderHoldsControlUntilRelease) {
  ControlAuthority a;
  EXPECT_FALSE(a.authorize("alice", kAlice));
  EXPECT_EQ(a.holder(), "alice");
  EXPECT_FALSE(a.authorize("alice", kAliceRoute));  // another writer of the same participant
  const auto refused = a.authorize("bob", kBob);
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("client 'bob' is not in control: another client holds control"), std::string::npos);
  EXPECT_EQ(refused->find("alice"), std::string::npos) << "the refusal reveals the holder: " << *refused;
  EXPECT_TRUE(a.take("bob", kBob));
  EXPECT_TRUE(a.release("bob", kBob));
  EXPECT_FALSE(a.release("alice", kAlice));
  EXPECT_FALSE(a.held());
  EXPECT_FALSE(a.authorize("bob", kBob));
  EXPECT_EQ(a.holder(), "bob");
}

TEST(ControlAuthority, TheClientIdTextFromAnotherParticipantGrantsNothing) {
  ControlAuthority a;
  EXPECT_FALSE(a.take("alice", kAlice));
  // Mallory sends as "alice" from her own participant: refused for commanding, release and take.
  EXPECT_TRUE(a.authorize("alice", kMallory));
  EXPECT_TRUE(a.release("alice", kMallory));
  EXPECT_TRUE(a.take("alice", kMallory));
  EXPECT_EQ(a.holderWriter().participant, kAlice.participant);
  // A second client id inside alice's participant is another client too.
  EXPECT_TRUE(a.authorize("alice2", kAlice));
  EXPECT_FALSE(a.authorize("alice", kAlice));
}

TEST(ControlAuthority, LostParticipantReleasesOnlyTheHolder) {
  ControlAuthority a;
  EXPECT_FALSE(a.take("alice", kAlice));
  EXPECT_FALSE(a.participantLost(999));
  EXPECT_EQ(a.holder(), "alice");
  EXPECT_TRUE(a.participantLost(kAlice.participant));
  EXPECT_FALSE(a.held());
  EXPECT_FALSE(a.authorize("bob", kBob));
}

TEST(SpscQueue, FullAndEmpty) {
  SpscQueue<int> q(2);
  int v = 1;
  EXPECT_TRUE(q.push(std::move(v)));
  v = 2;
  EXPECT_TRUE(q.push(std::move(v)));
  v = 3;
  EXPECT_FALSE(q.push(std::move(v)));
  int out = 0;
  EXPECT_TRUE(q.pop(out));
  EXPECT_EQ(out, 1);
  EXPECT_TRUE(q.pop(out));
  EXPECT_EQ(out, 2);
  EXPECT_FALSE(q.pop(out));
}

TEST(SpscQueue, TwoThreadsPassEveryValueInOrder) {
  SpscQueue<std::uint64_t> q(64);
  constexpr std::uint64_t kN = 100000;
  std::thread producer([&] {
    for (std::uint64_t i = 1; i <= kN;) {
      std::uint64_t v = i;
      if (q.push(std::move(v))) ++i;
    }
  });
  std::uint64_t expected = 1, v = 0;
  while (expected <= kN)
    if (q.pop(v)) {
      ASSERT_EQ(v, expected);
      ++expected;
    }
  producer.join();
}

}  // namespace
}  // namespace walk::server
