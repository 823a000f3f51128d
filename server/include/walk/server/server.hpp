#pragma once
// The long-running server: one robot (a Session) behind the DDS interface of one robot namespace.
// Four threads (docs/DDS.md, "Threads and clocks"):
//   - the request thread waits on the request readers (waitset), resolves each sample's writer to
//     its participant (the identity control authority is bound to), applies the per-client rate
//     limit, converts and validates each request (validation.hpp, with the robot-derived work
//     bounds: a malformed or unbounded request is rejected at once with its reason), hands the
//     valid ones to the control thread through a lock-free SPSC queue and watches the request
//     writers' liveliness (a lost holder releases control);
//   - the control thread runs the loop on its clock (loop_clock.hpp): at the start of a cycle it
//     drains the request queue (control authority, session handlers; they may allocate), then runs
//     the control step (Session::step, no allocation, no locks, no I/O) and queues the state sample
//     at the state rate. An idle lockstep loop (standing, nothing planned, no request) waits up to
//     one period for a request instead of spinning;
//   - the writer thread publishes what the other two queued (replies, status, alarms, the
//     scenario), the state thread the state samples. Their writers never wait on a reader
//     (keep-last histories, 10 ms max blocking, topics.hpp), so a dead or slow client cannot hold
//     up replies, status or state, and a burst of replies does not delay the state.
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>

#include "walk/server/loop_clock.hpp"
#include "walk/server/session.hpp"
#include "walk/server/validation.hpp"

namespace walk::server {

struct ServerOptions {
  std::string robot = "walker";  // DDS namespace: topics rt/<robot>/...
  std::uint32_t domain_id = 0;
  std::string dds_config;        // empty: the embedded loopback configuration
  // DDS Security (docs/SECURITY.md): an identity folder of role server made by walk-security;
  // empty: no security. Control authority is then bound to the authenticated identity.
  std::string security_dir;
  SessionOptions session;
  ClockMode clock = ClockMode::realtime;
  double state_rate_hz = 200.0;  // at most one sample per control cycle
  ValidationLimits limits;        // the robot-derived bounds are filled in (robotValidationLimits)
  std::size_t request_queue_capacity = 1024;
  // Per client (DDS participant): sustained requests per second and the burst above it; a request
  // over the limit is refused with the reason. 0: no limit.
  double client_rate_hz = 1000.0;
  double client_burst = 5000.0;
};

struct ServerCounters {
  // requests: every request sample taken; rejected_invalid: refused by validation; rejected_busy:
  // refused for a full queue; rejected_rate: refused by the rate limit; accepted / rejected_state:
  // the replies of the session and the control authority (a deferred reply counts when it is sent).
  std::atomic<std::uint64_t> requests{0}, rejected_invalid{0}, rejected_busy{0}, rejected_rate{0}, accepted{0},
      rejected_state{0}, states_published{0}, writers_lost{0}, replies_failed{0};
};

class Server {
 public:
  // Creates the DDS entities and the session. Throws std::runtime_error (bad robot name, DDS
  // failure, robot or scenario that does not load).
  explicit Server(const ServerOptions& options);
  ~Server();
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;

  void start();
  void stop();  // joins both threads; idempotent
  bool running() const { return running_.load(); }

  const ServerOptions& options() const { return options_; }
  const ValidationLimits& limits() const { return limits_; }  // with the robot-derived bounds
  const ServerCounters& counters() const { return counters_; }
  // Loop statistics; exact after stop(), approximate while running.
  LoopStats loopStats() const;
  double simTime_s() const { return sim_time_s_.load(); }
  std::uint64_t cycles() const { return cycles_.load(); }

 private:
  struct Dds;
  void controlLoop();
  void ddsLoop();
  void writerLoop();
  void stateLoop();
  void wakeWriter();
  bool idle() const;
  void handle(ReceivedRequest& r);

  ServerOptions options_;
  ValidationLimits limits_;
  ServerCounters counters_;
  std::unique_ptr<Dds> dds_;
  std::unique_ptr<Session> session_;
  std::unique_ptr<LoopClock> clock_;
  std::atomic<bool> running_{false}, stop_{false};
  std::atomic<double> sim_time_s_{0.0};
  std::atomic<std::uint64_t> cycles_{0};
  std::thread control_thread_, dds_thread_, writer_thread_, state_thread_;
};

}  // namespace walk::server
