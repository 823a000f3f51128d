#pragma once
// The control loop's clock. Real time: cycle k starts at t0 + k T on the monotonic wall clock
// (clock_nanosleep to an absolute deadline); the wake-up lateness of each cycle is its jitter, a
// cycle whose work ends after the next deadline is an overrun (the schedule then skips to the next
// future deadline, it does not try to catch up). Lockstep: cycles run back to back as fast as
// possible (automated tests), simulated time alone advances by T per cycle.
// Per-cycle records go into preallocated rings: waitNextCycle() does not allocate.
// Scheduling: in real time, start() moves the calling (control) thread to SCHED_FIFO at
// fifo_priority (default 40; the environment variable WALK_RT_PRIORITY overrides it, 0 = keep
// the normal scheduler); when the system refuses (no CAP_SYS_NICE / RLIMIT_RTPRIO) the loop runs
// at normal priority. LoopStats::fifo_priority says what was obtained. Other threads (DDS,
// planner) keep the normal scheduler: the loop sleeps most of each period, so they are not starved.
#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

namespace walk::server {

enum class ClockMode { realtime, lockstep };
const char* clockModeName(ClockMode mode);

struct LoopStats {
  std::uint64_t cycles = 0;
  std::uint64_t overruns = 0;
  double overrun_fraction = 0.0;
  double jitter_p50_s = 0.0, jitter_p99_s = 0.0, jitter_max_s = 0.0;  // real time only
  double work_p50_s = 0.0, work_p99_s = 0.0, work_max_s = 0.0;        // cycle compute time
  int fifo_priority = 0;  // SCHED_FIFO priority of the loop thread (0: normal scheduler)
  std::string summary() const;
};

class LoopClock {
 public:
  static constexpr int kDefaultFifoPriority = 40;
  // fifo_priority < 0: kDefaultFifoPriority, or WALK_RT_PRIORITY when set.
  LoopClock(ClockMode mode, double period_s, std::size_t record_capacity = 1 << 15, int fifo_priority = -1);
  ClockMode mode() const { return mode_; }
  double period_s() const { return period_s_; }
  void start();          // the first cycle starts now (real time: on the calling thread's scheduler, above)
  void waitNextCycle();  // end of a cycle's work: record it, sleep until the next deadline
  // Statistics over the recorded cycles (the last record_capacity); allocates, call off the loop.
  LoopStats stats() const;

 private:
  ClockMode mode_;
  double period_s_;
  std::int64_t period_ns_;
  std::int64_t next_deadline_ns_ = 0, cycle_start_ns_ = 0;
  int fifo_priority_requested_ = 0;
  std::atomic<int> fifo_priority_{0};
  std::vector<float> jitter_s_, work_s_;
  std::atomic<std::uint64_t> cycles_{0}, overruns_{0};
};

std::int64_t monotonicNanoseconds();

// The SCHED_FIFO priority a real-time loop asks for: WALK_RT_PRIORITY when set (0..99, else
// std::invalid_argument naming the value), LoopClock::kDefaultFifoPriority otherwise.
int realtimeFifoPriority();
// Moves the calling thread to SCHED_FIFO at `priority` (> 0); returns the priority obtained, 0
// when refused or priority <= 0 (the thread keeps its scheduler).
int setThreadFifoPriority(int priority);

}  // namespace walk::server
