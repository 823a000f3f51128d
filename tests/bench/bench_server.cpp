// Request-to-reply latency over DDS on loopback (server and client in this process, separate
// participants, the server in lockstep). Each iteration sends one request and waits for its reply.
//   ServerPingReply          a ping: DDS thread -> SPSC queue -> control loop (start of a cycle) -> reply
//   ServerInvalidReply       a malformed footstep list: rejected by the DDS thread's validation
//   ServerFootstepPlanReply  a valid 4-step plan: planned (gait + LQSI + IK) by the control loop,
//                            replied after the plan is ready (then aborted so the robot stands)
// p50 / p99 come from --benchmark_repetitions with the aggregates, or from the counters
// p50_us / p99_us reported per run (percentiles of the iterations' latencies).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>
#include <vector>

#include "walk/server/client.hpp"
#include "walk/server/dds_domain.hpp"
#include "walk/server/server.hpp"

namespace {

using namespace walk::server;

struct Rig {
  Rig() {
    o.robot = uniqueRobotName("bench");
    o.domain_id = testDomainId();
    o.clock = ClockMode::lockstep;
    server = std::make_unique<Server>(o);
    server->start();
    ClientOptions c;
    c.robot = o.robot;
    c.domain_id = o.domain_id;
    c.client_id = "bench";
    client = std::make_unique<Client>(c);
    client->waitForServer(10.0);
  }
  ~Rig() {
    client.reset();
    server->stop();
  }
  ServerOptions o;
  std::unique_ptr<Server> server;
  std::unique_ptr<Client> client;
};

void report(benchmark::State& state, std::vector<double>& us) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, static_cast<std::size_t>(0.99 * us.size()))];
}

template <typename MakeRequest>
void runLatency(benchmark::State& state, MakeRequest make, bool expect_accepted) {
  Rig rig;
  std::vector<double> us;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto reply = rig.client->request(make(), 5.0);
    const auto t1 = std::chrono::steady_clock::now();
    if (!reply || reply->accepted != expect_accepted) {
      state.SkipWithError(reply ? ("unexpected reply: " + reply->reason).c_str() : "no reply");
      break;
    }
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    if (expect_accepted && std::holds_alternative<FootstepRequest>(make())) {
      state.PauseTiming();
      rig.client->request(CommandRequest{{}, command::kAbort}, 5.0);
      LoadScenarioRequest reset;
      reset.reset = true;
      rig.client->request(reset, 5.0);
      state.ResumeTiming();
    }
  }
  report(state, us);
}

void BM_ServerPingReply(benchmark::State& state) {
  runLatency(state, [] { return Request(CommandRequest{{}, command::kPing}); }, true);
}
BENCHMARK(BM_ServerPingReply)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_ServerInvalidReply(benchmark::State& state) {
  runLatency(
      state,
      [] {
        FootstepRequest r;
        Footstep f;
        f.p_WSole.x() = std::numeric_limits<double>::quiet_NaN();
        r.steps.push_back(f);
        return Request(r);
      },
      false);
}
BENCHMARK(BM_ServerInvalidReply)->UseRealTime()->Unit(benchmark::kMicrosecond);

void BM_ServerFootstepPlanReply(benchmark::State& state) {
  runLatency(
      state,
      [] {
        // Four 3 cm steps of the small robot from its standing feet (soles at y = +-0.043 m).
        FootstepRequest r;
        const double y[2] = {0.0433, -0.0433};
        for (int i = 0; i < 4; ++i) {
          Footstep f;
          f.side = i % 2 == 0 ? robot_side::kRight : robot_side::kLeft;
          f.p_WSole = {0.03 * std::min(i + 1, 3), y[f.side], 0.0};
          r.steps.push_back(f);
        }
        return Request(r);
      },
      true);
}
BENCHMARK(BM_ServerFootstepPlanReply)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(20);

}  // namespace
