#pragma once
// The long-running server: one robot (a Session) behind the DDS interface of one robot namespace.
// Two threads:
//   - the DDS thread waits on the request readers (waitset, 1 ms timeout), converts and validates
//     each request (validation.hpp: a malformed request is rejected at once with its reason), hands
//     the valid ones to the control thread through a lock-free SPSC queue, watches the request
//     writers' liveliness (a lost writer may release control) and publishes what the control
//     thread queued (replies, status, alarms, the state sample, the scenario);
//   - the control thread runs the loop on its clock (loop_clock.hpp): at the start of a cycle it
//     drains the request queue (control authority, session handlers; they may allocate), then runs
//     the control step (Session::step, no allocation, no locks, no I/O) and queues the state sample
//     at the state rate.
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
  SessionOptions session;
  ClockMode clock = ClockMode::realtime;
  double state_rate_hz = 200.0;  // at most one sample per control cycle
  ValidationLimits limits;
  std::size_t request_queue_capacity = 1024;
};

struct ServerCounters {
  std::atomic<std::uint64_t> requests{0}, rejected_invalid{0}, rejected_busy{0}, accepted{0}, rejected_state{0},
      states_published{0}, writers_lost{0};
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
  const ServerCounters& counters() const { return counters_; }
  // Loop statistics; exact after stop(), approximate while running.
  LoopStats loopStats() const;
  double simTime_s() const { return sim_time_s_.load(); }
  std::uint64_t cycles() const { return cycles_.load(); }

 private:
  struct Dds;
  void controlLoop();
  void ddsLoop();
  void handle(ReceivedRequest& r);

  ServerOptions options_;
  ServerCounters counters_;
  std::unique_ptr<Dds> dds_;
  std::unique_ptr<Session> session_;
  std::unique_ptr<LoopClock> clock_;
  std::atomic<bool> running_{false}, stop_{false};
  std::atomic<double> sim_time_s_{0.0};
  std::atomic<std::uint64_t> cycles_{0};
  std::thread control_thread_, dds_thread_;
};

}  // namespace walk::server
