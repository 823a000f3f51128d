#pragma once
// The control loop's clock. Real time: cycle k starts at t0 + k T on the monotonic wall clock
// (clock_nanosleep to an absolute deadline); the wake-up lateness of each cycle is its jitter, a
// cycle whose work ends after the next deadline is an overrun (the schedule then skips to the next
// future deadline, it does not try to catch up). Lockstep: cycles run back to back as fast as
// possible (automated tests), simulated time alone advances by T per cycle.
// Per-cycle records go into preallocated rings: waitNextCycle() does not allocate.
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
  std::string summary() const;
};

class LoopClock {
 public:
  LoopClock(ClockMode mode, double period_s, std::size_t record_capacity = 1 << 15);
  ClockMode mode() const { return mode_; }
  double period_s() const { return period_s_; }
  void start();          // the first cycle starts now
  void waitNextCycle();  // end of a cycle's work: record it, sleep until the next deadline
  // Statistics over the recorded cycles (the last record_capacity); allocates, call off the loop.
  LoopStats stats() const;

 private:
  ClockMode mode_;
  double period_s_;
  std::int64_t period_ns_;
  std::int64_t next_deadline_ns_ = 0, cycle_start_ns_ = 0;
  std::vector<float> jitter_s_, work_s_;
  std::atomic<std::uint64_t> cycles_{0}, overruns_{0};
};

std::int64_t monotonicNanoseconds();

}  // namespace walk::server
