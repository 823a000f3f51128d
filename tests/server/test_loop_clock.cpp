// The control loop's clock (loop_clock.hpp): cycle and overrun counting, the real-time thread's
// scheduler, bad configuration named. No timing assertions: an overrun is forced by working three
// periods in one cycle.
#include <gtest/gtest.h>

#include <pthread.h>
#include <sched.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <thread>

#include "walk/server/loop_clock.hpp"

namespace walk::server {
namespace {

TEST(LoopClock, LockstepCountsCyclesWithoutJitterOrOverruns) {
  LoopClock c(ClockMode::lockstep, 0.005, 64);
  c.start();
  for (int i = 0; i < 100; ++i) c.waitNextCycle();
  const LoopStats s = c.stats();
  EXPECT_EQ(s.cycles, 100u);
  EXPECT_EQ(s.overruns, 0u);
  EXPECT_EQ(s.jitter_max_s, 0.0);
  EXPECT_EQ(s.fifo_priority, 0);
}

TEST(LoopClock, RealTimeCountsACycleThatWorksThreePeriodsAsAnOverrun) {
  LoopClock c(ClockMode::realtime, 0.002, 64, 0);
  c.start();
  for (int i = 0; i < 10; ++i) {
    if (i == 5) std::this_thread::sleep_for(std::chrono::milliseconds(6));
    c.waitNextCycle();
  }
  const LoopStats s = c.stats();
  EXPECT_EQ(s.cycles, 10u);
  EXPECT_GE(s.overruns, 1u);
  EXPECT_GE(s.work_max_s, 0.006);
  EXPECT_EQ(s.fifo_priority, 0);  // 0 requested: the normal scheduler
  EXPECT_NE(s.summary().find("normal scheduler"), std::string::npos) << s.summary();
}

TEST(LoopClock, RealTimeStartPutsTheLoopThreadOnTheSchedulerItReports) {
  LoopStats s;
  int policy = -1;
  std::thread t([&] {
    LoopClock c(ClockMode::realtime, 0.002, 64, 10);
    c.start();
    c.waitNextCycle();
    sched_param sp{};
    pthread_getschedparam(pthread_self(), &policy, &sp);
    s = c.stats();
  });
  t.join();
  // SCHED_FIFO 10 when the system allows it, else the normal scheduler - and the stats agree.
  if (s.fifo_priority > 0) {
    EXPECT_EQ(s.fifo_priority, 10);
    EXPECT_EQ(policy, SCHED_FIFO);
  } else {
    EXPECT_NE(policy, SCHED_FIFO);
  }
}

TEST(LoopClock, RejectsABadPeriodAndABadPriorityVariable) {
  EXPECT_THROW(LoopClock(ClockMode::realtime, 0.0), std::invalid_argument);
  setenv("WALK_RT_PRIORITY", "high", 1);
  try {
    LoopClock c(ClockMode::realtime, 0.005);
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'high'"), std::string::npos) << e.what();
  }
  setenv("WALK_RT_PRIORITY", "0", 1);
  EXPECT_NO_THROW(LoopClock(ClockMode::realtime, 0.005));
  unsetenv("WALK_RT_PRIORITY");
}

}  // namespace
}  // namespace walk::server
