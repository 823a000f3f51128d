#include "walk/server/loop_clock.hpp"

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace walk::server {

const char* clockModeName(ClockMode mode) { return mode == ClockMode::realtime ? "realtime" : "lockstep"; }

std::int64_t monotonicNanoseconds() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1000000000LL + ts.tv_nsec;
}

int realtimeFifoPriority() {
  if (const char* env = std::getenv("WALK_RT_PRIORITY")) {
    char* end = nullptr;
    const long v = std::strtol(env, &end, 10);
    if (end == env || *end != '\0' || v < 0 || v > 99)
      throw std::invalid_argument(std::string("WALK_RT_PRIORITY is '") + env + "', not a priority 0..99");
    return static_cast<int>(v);
  }
  return LoopClock::kDefaultFifoPriority;
}

int setThreadFifoPriority(int priority) {
  if (priority <= 0) return 0;
  sched_param sp{};
  sp.sched_priority = priority;
  return pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp) == 0 ? priority : 0;
}

LoopClock::LoopClock(ClockMode mode, double period_s, std::size_t record_capacity, int fifo_priority)
    : mode_(mode),
      period_s_(period_s),
      period_ns_(static_cast<std::int64_t>(std::llround(period_s * 1e9))),
      jitter_s_(record_capacity, 0.0f),
      work_s_(record_capacity, 0.0f) {
  fifo_priority_requested_ = fifo_priority >= 0 ? fifo_priority : mode == ClockMode::realtime ? realtimeFifoPriority() : 0;
  if (fifo_priority_requested_ > 99)
    throw std::invalid_argument("LoopClock: fifo_priority " + std::to_string(fifo_priority_requested_) + " is above 99");
  if (!(period_s > 0.0) || !std::isfinite(period_s))
    throw std::invalid_argument("LoopClock: period_s is " + std::to_string(period_s) + ", not positive");
  if (record_capacity == 0) throw std::invalid_argument("LoopClock: record_capacity must be positive");
}

void LoopClock::start() {
  fifo_priority_ = 0;
  if (mode_ == ClockMode::realtime) fifo_priority_ = setThreadFifoPriority(fifo_priority_requested_);
  cycle_start_ns_ = monotonicNanoseconds();
  next_deadline_ns_ = cycle_start_ns_ + period_ns_;
  cycles_ = 0;
  overruns_ = 0;
}

void LoopClock::waitNextCycle() {
  const std::int64_t end = monotonicNanoseconds();
  const std::uint64_t k = cycles_.load(std::memory_order_relaxed);
  const std::size_t slot = k % work_s_.size();
  work_s_[slot] = static_cast<float>((end - cycle_start_ns_) * 1e-9);
  if (mode_ == ClockMode::lockstep) {
    jitter_s_[slot] = 0.0f;
    cycle_start_ns_ = end;
    cycles_.store(k + 1, std::memory_order_relaxed);
    return;
  }
  if (end > next_deadline_ns_) {
    overruns_.fetch_add(1, std::memory_order_relaxed);
    // Skip to the next deadline in the future.
    const std::int64_t missed = (end - next_deadline_ns_) / period_ns_ + 1;
    next_deadline_ns_ += missed * period_ns_;
  }
  timespec ts{static_cast<time_t>(next_deadline_ns_ / 1000000000LL), static_cast<long>(next_deadline_ns_ % 1000000000LL)};
  while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, nullptr) != 0) {
  }
  const std::int64_t woke = monotonicNanoseconds();
  jitter_s_[slot] = static_cast<float>((woke - next_deadline_ns_) * 1e-9);
  cycle_start_ns_ = woke;
  next_deadline_ns_ += period_ns_;
  cycles_.store(k + 1, std::memory_order_relaxed);
}

LoopStats LoopClock::stats() const {
  LoopStats s;
  s.cycles = cycles_.load();
  s.overruns = overruns_.load();
  s.overrun_fraction = s.cycles ? double(s.overruns) / double(s.cycles) : 0.0;
  s.fifo_priority = fifo_priority_.load();
  const std::size_t n = std::min<std::size_t>(s.cycles, work_s_.size());
  if (n == 0) return s;
  auto pct = [&](const std::vector<float>& v, double& p50, double& p99, double& mx) {
    std::vector<float> c(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(n));
    std::sort(c.begin(), c.end());
    p50 = c[n / 2];
    p99 = c[std::min(n - 1, static_cast<std::size_t>(0.99 * double(n)))];
    mx = c.back();
  };
  pct(jitter_s_, s.jitter_p50_s, s.jitter_p99_s, s.jitter_max_s);
  pct(work_s_, s.work_p50_s, s.work_p99_s, s.work_max_s);
  return s;
}

std::string LoopStats::summary() const {
  char sched[32] = "normal scheduler";
  if (fifo_priority > 0) std::snprintf(sched, sizeof sched, "SCHED_FIFO %d", fifo_priority);
  char buf[360];
  std::snprintf(buf, sizeof buf,
                "%llu cycles, %llu overruns (%.4f %%), jitter p50 %.1f us p99 %.1f us max %.1f us, "
                "work p50 %.1f us p99 %.1f us max %.1f us, %s",
                static_cast<unsigned long long>(cycles), static_cast<unsigned long long>(overruns), 100.0 * overrun_fraction,
                jitter_p50_s * 1e6, jitter_p99_s * 1e6, jitter_max_s * 1e6, work_p50_s * 1e6, work_p99_s * 1e6,
                work_max_s * 1e6, sched);
  return buf;
}

}  // namespace walk::server
