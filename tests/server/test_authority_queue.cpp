// One commanding client at a time, and the SPSC queue between the threads.
#include <gtest/gtest.h>

#include <thread>

#include "walk/server/control_authority.hpp"
#include "walk/server/spsc_queue.hpp"

namespace walk::server {
namespace {

TEST(ControlAuthority, FirstCommanderHoldsControlUntilRelease) {
  ControlAuthority a;
  EXPECT_FALSE(a.authorize("alice", 11));
  EXPECT_EQ(a.holder(), "alice");
  const auto refused = a.authorize("bob", 22);
  ASSERT_TRUE(refused);
  EXPECT_NE(refused->find("client 'bob' is not in control: client 'alice' holds control"), std::string::npos);
  EXPECT_TRUE(a.take("bob", 22));
  EXPECT_TRUE(a.release("bob"));
  EXPECT_FALSE(a.release("alice"));
  EXPECT_FALSE(a.held());
  EXPECT_FALSE(a.authorize("bob", 22));
  EXPECT_EQ(a.holder(), "bob");
}

TEST(ControlAuthority, LostWriterReleasesOnlyTheHolder) {
  ControlAuthority a;
  EXPECT_FALSE(a.take("alice", 11));
  EXPECT_FALSE(a.writerLost(99));
  EXPECT_EQ(a.holder(), "alice");
  EXPECT_TRUE(a.writerLost(11));
  EXPECT_FALSE(a.held());
  EXPECT_FALSE(a.authorize("bob", 22));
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
