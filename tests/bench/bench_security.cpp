// DDS Security on versus off in the same run (issue 19, docs/PERFORMANCE.md "DDS Security"):
//   SecurityReplan/0 (off) and /1 (on): a walk-server child process on the wall clock (real time,
//   planner thread), on loopback, without or with `--security` (an identity folder made by
//   walk-security in a temporary folder); a client in this process (the commander identity when
//   on) sends 50 pings (ping_p50_ms / ping_p99_ms: the DDS round trip through the control loop,
//   standing), starts a long route and then, every 0.3 s while the robot walks, sends a new route that
//   re-plans the walk. In real time a re-plan waits for the take-over at the landing of the step in
//   progress (docs/SERVER.md), so its latency is mostly the gait's timing. Counters: rtt_p50_ms / rtt_p99_ms from sending the route to its reply (the
//   reply follows the plan: DDS both ways + re-plan), replan_p50_ms / replan_p99_ms the server's
//   own re-plan latency (request arrival to plan ready, from the `replanned` statuses),
//   state_hz the state samples the client received per second of wall time (the server publishes
//   200 Hz), replans. WALK_SECURITY_BENCH_REPLANS sets the re-plans per run (default 10).
// The two domains use their own ids (the in-process servers of bench_server.cpp use testDomainId()).
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "walk/server/client.hpp"
#include "walk/server/dds_domain.hpp"
#include "walk/server/events.hpp"
#include "walk/server/server_process.hpp"
#include "walk/server/topics.hpp"
#include "walk_msgs.h"

namespace {

using namespace walk::server;
namespace fs = std::filesystem;

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5))];
}

const fs::path& pki() {
  static const fs::path dir = [] {
    fs::path d = fs::temp_directory_path() / ("walk_bench_pki_" + std::to_string(::getpid()));
    fs::remove_all(d);
    const std::string cmd = std::string(WALK_SOURCE_DIR) + "/server/tools/walk-security init " + d.string() + " >/dev/null";
    if (std::system(cmd.c_str()) != 0) return fs::path();
    return d;
  }();
  return dir;
}

void BM_SecurityReplan(benchmark::State& state) {
  const bool secure = state.range(0) != 0;
  if (secure && pki().empty()) {
    state.SkipWithError("walk-security init failed");
    return;
  }
  const int replans = std::getenv("WALK_SECURITY_BENCH_REPLANS") ? std::atoi(std::getenv("WALK_SECURITY_BENCH_REPLANS")) : 10;
  const std::uint32_t domain = 1 + static_cast<std::uint32_t>(::getpid() + (secure ? 133 : 67)) % 200;
  const std::string robot = uniqueRobotName(secure ? "bsec_on" : "bsec_off");
  std::vector<std::string> args{"--robot", robot, "--domain", std::to_string(domain), "--clock", "realtime"};
  if (secure) {
    args.push_back("--security");
    args.push_back((pki() / "server").string());
  }
  ServerProcess server(defaultServerExecutable(""), args, fs::temp_directory_path() / (robot + ".log"));
  ClientOptions co;
  co.robot = robot;
  co.domain_id = domain;
  if (secure) co.security_dir = (pki() / "commander").string();
  Client client(co);
  if (!client.waitForServer(30.0)) {
    state.SkipWithError("no server within 30 s");
    return;
  }
  // Every state sample that arrives: a reader of its own (best effort, keep last 1000) on the
  // client's participant (the same identity).
  dds_qos_t* sq = topics::stateQos();
  dds_qset_history(sq, DDS_HISTORY_KEEP_LAST, 1000);
  const dds_entity_t state_topic = dds_create_topic(client.participant(), &walk_msg_dds__RobotState__desc,
                                                    topics::name(robot, topics::kState).c_str(), nullptr, nullptr);
  const dds_entity_t state_reader = dds_create_reader(client.participant(), state_topic, sq, nullptr);
  dds_delete_qos(sq);
  std::size_t states = 0;
  auto countStates = [&] {
    for (;;) {
      void* samples[64] = {};
      dds_sample_info_t infos[64];
      const int n = dds_take(state_reader, samples, infos, 64, 64);
      for (int i = 0; i < n; ++i) states += infos[i].valid_data;
      if (n > 0) dds_return_loan(state_reader, samples, n);
      if (n < 64) return;
    }
  };
  std::vector<double> rtt_ms, replan_ms;
  double wall_s = 0.0;
  std::vector<double> ping_ms;
  for (auto _ : state) {
    // The DDS round trip alone: 50 pings (request -> control loop -> reply), robot standing.
    for (int i = 0; i < 50; ++i) {
      CommandRequest ping;
      ping.command = command::kPing;
      const auto s = std::chrono::steady_clock::now();
      auto r = client.request(ping, 10.0);
      if (!r) {
        state.SkipWithError("a ping was unanswered");
        return;
      }
      ping_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s).count());
    }
    RouteRequest start;
    start.waypoints.push_back({1.5, 0.0, 0.0});
    auto r0 = client.request(start, 30.0);
    if (!r0 || !r0->accepted) {
      state.SkipWithError("the first route was refused or unanswered");
      return;
    }
    client.latestState(5.0);
    countStates();
    states = 0;
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < replans; ++i) {
      std::this_thread::sleep_for(std::chrono::milliseconds(300));
      countStates();
      RouteRequest again;
      again.waypoints.push_back({1.5, (i % 2 == 0 ? 0.05 : -0.05), 0.0});
      const auto s = std::chrono::steady_clock::now();
      auto r = client.request(again, 30.0);
      rtt_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - s).count());
      if (!r || !r->accepted) {
        state.SkipWithError("a re-plan route was refused or unanswered");
        return;
      }
      for (const auto& w : client.takeWalkingStatus())
        if (w.status == walking_status::kReplanned || w.status == walking_status::kStarted)
          if (w.replan_latency_s > 0) replan_ms.push_back(w.replan_latency_s * 1e3);
    }
    countStates();
    wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CommandRequest abort;
    abort.command = command::kAbort;
    client.request(abort, 10.0);
  }
  state.counters["ping_p50_ms"] = percentile(ping_ms, 0.5);
  state.counters["ping_p99_ms"] = percentile(ping_ms, 0.99);
  state.counters["rtt_p50_ms"] = percentile(rtt_ms, 0.5);
  state.counters["rtt_p99_ms"] = percentile(rtt_ms, 0.99);
  state.counters["replan_p50_ms"] = percentile(replan_ms, 0.5);
  state.counters["replan_p99_ms"] = percentile(replan_ms, 0.99);
  state.counters["replans"] = static_cast<double>(rtt_ms.size());
  state.counters["state_hz"] = wall_s > 0 ? static_cast<double>(states) / wall_s : 0.0;
}
BENCHMARK(BM_SecurityReplan)->Arg(0)->Arg(1)->Iterations(1)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
