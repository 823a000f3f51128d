// Request-to-reply latency over DDS on loopback (server and client in this process, separate
// participants, the server in lockstep). Each iteration sends one request and waits for its reply.
//   ServerPingReply/0        a ping: request thread -> SPSC queue -> control loop (start of a cycle) ->
//                            writer thread -> reply
//   ServerPingReply/1        the same with a dead client on the domain: a walk-cli watching the
//                            robot killed -9 before the run (its reliable readers stay matched,
//                            never acknowledging, until its lease expires)
//   ServerInvalidReply       a malformed footstep list: rejected by the DDS thread's validation
//   ServerFootstepPlanReply  a valid 4-step plan from standing: planned by the control loop (gait,
//                            controller start), replied after the plan is ready (then reset)
//   ServerTerrainEditReplan  a terrain edit touching the walked path (a stair raised 1 cm ahead of the
//                            robot) -> the new plan's walking status `replanned` at the client
//                            (the re-plan latency over DDS; see the function)
//   SessionReplanWhileWalking  live re-planning without DDS: while a route is walked, every 30
//                            cycles a new 6-step plan overrides it (Session in lockstep mode: the
//                            job runs in the handler). Counters: plan_p50_us / plan_p99_us from the
//                            request's arrival to the plan ready (gait generated + spliced + the
//                            spare WalkingController started on it), gait_p50_us / gait_p99_us to
//                            the gait ready (GaitGenerator + splice + LQSI re-plan) only;
//                            cpu_p50_us / cpu_p99_us: the handler's thread CPU time (what is left
//                            of the latency when preemption by other processes is taken out).
//   SessionRouteReplan5m     live re-planning of the footstep benchmark's 5 m route (scaled by the
//                            small robot's leg length: 1.42 m) over 20 seeded random obstacles
//                            (bench_random_layout.hpp, FootstepPlan5mRandom20's layouts 1000...):
//                            the layout added by terrain edits, the route started, then every 30
//                            cycles the same route requested again while it is walked (a re-plan
//                            from the step in progress: the route planner and, where the
//                            primitives fail, the footstep search, then the gait as above); the
//                            next layout when the walk ends. Counters as SessionReplanWhileWalking,
//                            refused (re-plans rejected), layouts.
//   RealtimeWalk             the real-time loop over a long walk: a Server on the wall clock (planner
//                            thread) in this process, a client walking the small robot back and
//                            forth (routes to x = 0.5 m and back) for WALK_REALTIME_WALK_S seconds
//                            of wall time (default 5; docs/SERVER.md uses 60). Counters: cycles and
//                            overruns during the walk (overrun_pct), the wake-up jitter p50 / p99 /
//                            max and the cycle work p99 over the whole run (loop_clock.hpp), routes,
//                            falls, load_avg_1min at the end. Argument `can`: 0 the simulated motors,
//                            1 the `can` motor backend (CanMotors, hub and emulated drives at the
//                            loop's SCHED_FIFO priority, BulletJointPlant).
// p50 / p99 come from --benchmark_repetitions with the aggregates, or from the counters
// p50_us / p99_us reported per run (percentiles of the iterations' latencies).
#include <benchmark/benchmark.h>

#include <pthread.h>
#include <sched.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "walk/server/client.hpp"
#include "walk/server/dds_domain.hpp"
#include "walk/server/loop_clock.hpp"
#include "walk/server/server.hpp"
#include "walk/server/server_process.hpp"
#include "walk/server/session.hpp"

#include "bench_gait_limits.hpp"
#include "bench_random_layout.hpp"

#include <csignal>

namespace {

using namespace walk::server;

// A walk-cli watching the robot, killed -9 once it printed a state line: a dead reader.
std::unique_ptr<ServerProcess> deadClient(const ServerOptions& o) {
  const std::string out = "/tmp/walk_bench_dead_client_" + o.robot + ".txt";
  auto cli = std::make_unique<ServerProcess>(
      std::string(WALK_BINARY_DIR) + "/clients/walk_cli/walk-cli",
      std::vector<std::string>{"--robot", o.robot, "--domain", std::to_string(o.domain_id), "--client-id", "victim",
                               "watch", "--seconds", "60"},
      out);
  const auto t0 = std::chrono::steady_clock::now();
  for (;;) {
    std::ifstream in(out);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find("standing") != std::string::npos) break;
    if (std::chrono::steady_clock::now() - t0 > std::chrono::seconds(10)) return nullptr;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  cli->kill(SIGKILL);
  while (cli->alive()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  std::remove(out.c_str());
  return cli;
}

struct Rig {
  explicit Rig(bool dead_client = false) {
    o.robot = uniqueRobotName("bench");
    o.domain_id = testDomainId();
    o.clock = ClockMode::lockstep;
    o.client_rate_hz = 0.0;  // back-to-back requests
    server = std::make_unique<Server>(o);
    server->start();
    ClientOptions c;
    c.robot = o.robot;
    c.domain_id = o.domain_id;
    c.client_id = "bench";
    client = std::make_unique<Client>(c);
    client->waitForServer(10.0);
    if (dead_client) dead = deadClient(o);
  }
  ~Rig() {
    client.reset();
    server->stop();
  }
  ServerOptions o;
  std::unique_ptr<Server> server;
  std::unique_ptr<Client> client;
  std::unique_ptr<ServerProcess> dead;
};

double loadAverage1min() {
  std::ifstream f("/proc/loadavg");
  double l = -1.0;
  f >> l;
  return l;
}

// The q-quantile of v (0: the smallest, 1: the largest; 0 when empty).
double percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
}

void report(benchmark::State& state, std::vector<double>& us) {
  if (us.empty()) return;
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, static_cast<std::size_t>(0.99 * us.size()))];
}

template <typename MakeRequest>
void runLatency(benchmark::State& state, MakeRequest make, bool expect_accepted, bool dead_client = false) {
  Rig rig(dead_client);
  if (dead_client && !rig.dead) {
    state.SkipWithError("the walk-cli to kill saw no state within 10 s");
    return;
  }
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
  runLatency(state, [] { return Request(CommandRequest{{}, command::kPing}); }, true, state.range(0) == 1);
}
BENCHMARK(BM_ServerPingReply)->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMicrosecond);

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

// A terrain edit that touches the walked path, over DDS: per iteration (untimed) the robot is
// reset, a 2 cm stair added at x = 0.30..0.60 m and a route to its top (0.48, 0) started; after two
// completed steps the client sends `terrain move` dz = +0.01 m on the stair (timed from here), and
// the time is taken when its walking status `replanned` (the new plan's) arrives. Counters:
// p50_us / p99_us of that edit -> status latency, server_p50_us / server_p99_us the server's own
// part (request arrival -> plan ready, WalkingStatus::replan_latency_s), reply_p50_us the edit's
// reply, missed (edits with no re-plan status within 10 s).
void BM_ServerTerrainEditReplan(benchmark::State& state) {
  Rig rig;
  std::vector<double> us, server_us, reply_us;
  int missed = 0;
  auto untilSeen = [&](auto pred, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (std::chrono::steady_clock::now() < end) {
      if (pred()) return true;
      std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    return pred();
  };
  for (auto _ : state) {
    state.PauseTiming();
    LoadScenarioRequest reset;
    reset.reset = true;
    rig.client->request(reset, 10.0);
    TerrainEditRequest add;
    add.object_id = "stair";
    add.center_m = {0.45, 0.0, 0.01};
    add.size_m = {0.30, 0.50, 0.02};
    auto added = rig.client->request(add, 10.0);
    RouteRequest route;
    route.waypoints = {{0.48, 0.0, 0.0}};
    auto started = rig.client->request(route, 10.0);
    if (!added || !added->accepted || !started || !started->accepted) {
      state.SkipWithError(started ? ("route refused: " + started->reason).c_str() : "no reply to the route");
      break;
    }
    rig.client->takeWalkingStatus();
    int completed = 0;
    if (!untilSeen(
            [&] {
              for (const auto& f : rig.client->takeFootstepStatus()) completed += f.status == footstep_status::kCompleted;
              return completed >= 2;
            },
            30.0)) {
      state.SkipWithError("the route did not complete two steps within 30 s");
      break;
    }
    TerrainEditRequest raise;
    raise.action = terrain_action::kMove;
    raise.object_id = "stair";
    raise.delta_m = {0.0, 0.0, 0.01};
    state.ResumeTiming();
    const auto t0 = std::chrono::steady_clock::now();
    auto reply = rig.client->request(raise, 10.0);
    const auto t_reply = std::chrono::steady_clock::now();
    double server_s = -1.0;
    const bool seen = reply && reply->accepted && untilSeen(
                                                      [&] {
                                                        for (const auto& w : rig.client->takeWalkingStatus())
                                                          if (w.status == walking_status::kReplanned && server_s < 0.0)
                                                            server_s = w.replan_latency_s;
                                                        return server_s >= 0.0;
                                                      },
                                                      10.0);
    const auto t1 = std::chrono::steady_clock::now();
    state.PauseTiming();
    if (!reply || !reply->accepted) {
      state.SkipWithError(reply ? ("edit refused: " + reply->reason).c_str() : "no reply to the edit");
      break;
    }
    if (seen) {
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      server_us.push_back(1e6 * server_s);
      reply_us.push_back(std::chrono::duration<double, std::micro>(t_reply - t0).count());
    } else {
      ++missed;
    }
    rig.client->request(CommandRequest{{}, command::kAbort}, 10.0);
    state.ResumeTiming();
  }
  state.counters["p50_us"] = percentile(us, 0.5);
  state.counters["p99_us"] = percentile(us, 0.99);
  state.counters["server_p50_us"] = percentile(server_us, 0.5);
  state.counters["server_p99_us"] = percentile(server_us, 0.99);
  state.counters["reply_p50_us"] = percentile(reply_us, 0.5);
  state.counters["missed"] = missed;
  state.counters["load_avg_1min"] = loadAverage1min();
}
BENCHMARK(BM_ServerTerrainEditReplan)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(20);

// The set-up the two in-process re-plan benchmarks share: the benchmark thread at the planner
// thread's priority (Arg 1: SCHED_FIFO LoopClock::kDefaultFifoPriority - 1; 0: normal, the
// scheduler as it was restored at the end), a Session in lockstep, cycles with the events drained,
// and the re-plans' latencies and thread CPU time as counters.
class SessionReplanRig {
 public:
  explicit SessionReplanRig(benchmark::State& state)
      : state_(state),
        fifo_(state.range(0) ? setThreadFifoPriority(LoopClock::kDefaultFifoPriority - 1) : 0),
        events_(1 << 16),
        session_(SessionOptions{}, events_) {}
  ~SessionReplanRig() {
    if (fifo_ > 0) {
      sched_param sp{};
      pthread_setschedparam(pthread_self(), SCHED_OTHER, &sp);
    }
  }
  // False (and the benchmark skipped) when Arg 1 asked for SCHED_FIFO and the system refused it.
  bool ready() {
    if (state_.range(0) && fifo_ == 0) {
      state_.SkipWithError("SCHED_FIFO refused on this system");
      return false;
    }
    return true;
  }
  Session& session() { return session_; }
  void cycles(int n) {
    Event e;
    for (int i = 0; i < n; ++i) {
      session_.beginCycle();
      session_.step();
      while (events_.pop(e)) {
      }
    }
  }
  // One timed request (the benchmark's timing resumed around it); its latencies are kept when
  // accepted. Returns the handler's result.
  template <typename Submit>
  HandlerResult replan(Submit submit) {
    state_.ResumeTiming();
    timespec c0{}, c1{};
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c0);
    HandlerResult h = submit();
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &c1);
    state_.PauseTiming();
    if (!h.reason) {
      plan_us_.push_back(1e6 * session_.lastPlanLatency_s());
      gait_us_.push_back(1e6 * session_.lastGaitLatency_s());
      cpu_us_.push_back(1e6 * (double(c1.tv_sec - c0.tv_sec) + 1e-9 * double(c1.tv_nsec - c0.tv_nsec)));
    }
    return h;
  }
  void report() {
    state_.counters["plan_p50_us"] = percentile(plan_us_, 0.5);
    state_.counters["plan_p99_us"] = percentile(plan_us_, 0.99);
    state_.counters["plan_max_us"] = percentile(plan_us_, 1.0);
    state_.counters["gait_p50_us"] = percentile(gait_us_, 0.5);
    state_.counters["gait_p99_us"] = percentile(gait_us_, 0.99);
    state_.counters["cpu_p50_us"] = percentile(cpu_us_, 0.5);
    state_.counters["cpu_p99_us"] = percentile(cpu_us_, 0.99);
    state_.counters["replans"] = static_cast<double>(plan_us_.size());
    state_.counters["fifo_priority"] = fifo_;
    state_.counters["load_avg_1min"] = loadAverage1min();
  }

 private:
  benchmark::State& state_;
  int fifo_;
  EventQueue events_;
  Session session_;
  std::vector<double> plan_us_, gait_us_, cpu_us_;
};

void BM_SessionReplanWhileWalking(benchmark::State& state) {
  SessionReplanRig rig(state);
  if (!rig.ready()) return;
  Session& session = rig.session();
  ReplyTo none;
  auto startRoute = [&] {
    RouteRequest r;
    r.waypoints = {{0.6, 0.0, 0.0}};
    return !session.route(r, monotonicSeconds(), none).reason;
  };
  if (!startRoute()) {
    state.SkipWithError("the route does not plan");
    return;
  }
  rig.cycles(400);
  for (auto _ : state) {
    state.PauseTiming();
    rig.cycles(30);
    if (session.mode() != robot_mode::kWalking) {
      LoadScenarioRequest reset;
      reset.reset = true;
      session.loadScenario(reset);
      startRoute();
      rig.cycles(400);
    }
    StateSample st(session.model().nq());
    session.fillState(st);
    const double x = std::max(st.X_WSole[0].p.x(), st.X_WSole[1].p.x()) + 0.03;
    FootstepRequest r;
    for (int k = 0; k < 6; ++k) {
      Footstep f;
      f.side = k % 2 == 0 ? robot_side::kRight : robot_side::kLeft;
      f.p_WSole = {x + 0.03 * std::min(k, 4), f.side == robot_side::kLeft ? 0.0433 : -0.0433, 0.0};
      r.steps.push_back(f);
    }
    const auto h = rig.replan([&] { return session.footsteps(r, monotonicSeconds(), none); });
    state.ResumeTiming();
    if (h.reason) {
      state.SkipWithError(("re-plan rejected: " + *h.reason).c_str());
      break;
    }
  }
  rig.report();
}
BENCHMARK(BM_SessionReplanWhileWalking)->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(100);

// Arg as SessionReplanWhileWalking (1: SCHED_FIFO at the planner thread's priority).
void BM_SessionRouteReplan5m(benchmark::State& state) {
  SessionReplanRig rig(state);  // the small robot
  if (!rig.ready()) return;
  Session& session = rig.session();
  const walk::gait::GaitLimits& L = walk::bench::limitsOf(SessionOptions{}.model);
  const double scale = L.leg_length_m / 0.72;  // the benchmark's corridor for the leg length
  RouteRequest route;
  route.waypoints = {{5.0 * scale, 0.0, 0.0}};
  ReplyTo none;
  auto cycles = [&](int n) { rig.cycles(n); };
  unsigned layout = 0;
  int layouts = 0;
  // The next layout whose route plans from standing at the origin, walked for 2 s.
  auto startLayout = [&] {
    for (int tries = 0; tries < 32; ++tries, ++layout) {
      LoadScenarioRequest reset;
      reset.reset = true;
      session.loadScenario(reset);
      cycles(10);
      const walk::terrain::Terrain t = walk::bench::randomLayout(1000 + layout % 32, L, scale);
      bool added = true;
      for (const walk::terrain::TerrainObject& o : t.objects()) {
        TerrainEditRequest add;
        add.object_id = o.id;
        add.center_m = {o.center_xy_m.x(), o.center_xy_m.y(), 0.5 * (o.bottom_z_m + o.top_z_m)};
        add.size_m = {2.0 * o.half_size_m.x(), 2.0 * o.half_size_m.y(), o.top_z_m - o.bottom_z_m};
        add.yaw_rad = o.yaw_rad;
        added = added && !session.terrainEdit(add, monotonicSeconds()).reason;
      }
      if (added && !session.route(route, monotonicSeconds(), none).reason) {
        cycles(400);
        if (session.mode() == robot_mode::kWalking) {
          ++layout;
          ++layouts;
          return true;
        }
      }
    }
    return false;
  };
  if (!startLayout()) {
    state.SkipWithError("no layout's route plans");
    return;
  }
  int refused = 0;
  for (auto _ : state) {
    state.PauseTiming();
    cycles(30);
    if (session.mode() != robot_mode::kWalking && !startLayout()) {
      state.SkipWithError("no layout's route plans");
      break;
    }
    const auto h = rig.replan([&] { return session.route(route, monotonicSeconds(), none); });
    state.ResumeTiming();
    if (h.reason) ++refused;
  }
  rig.report();
  state.counters["refused"] = refused;
  state.counters["layouts"] = layouts;
}
BENCHMARK(BM_SessionRouteReplan5m)->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kMillisecond)->Iterations(100);

void BM_RealtimeWalk(benchmark::State& state) {
  const char* env = std::getenv("WALK_REALTIME_WALK_S");
  const double walk_s = env ? std::atof(env) : 5.0;
  if (!(walk_s > 0.0)) {
    state.SkipWithError("WALK_REALTIME_WALK_S must be a positive number of seconds");
    return;
  }
  for (auto _ : state) {
    ServerOptions o;
    o.robot = uniqueRobotName("rt");
    o.domain_id = testDomainId();
    o.clock = ClockMode::realtime;
    if (state.range(0) == 1) o.session.motor_backend.kind = MotorBackendKind::can;
    Server server(o);
    server.start();
    ClientOptions c;
    c.robot = o.robot;
    c.domain_id = o.domain_id;
    c.client_id = "rt-bench";
    Client client(c);
    if (!client.waitForServer(10.0)) {
      state.SkipWithError("no server");
      break;
    }
    // Routes back and forth until walk_s of wall time; each leg waits for its end.
    const LoopStats s0 = server.loopStats();
    const auto t0 = std::chrono::steady_clock::now();
    int routes = 0, falls = 0, failed = 0;
    std::string error;
    while (std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < walk_s && error.empty()) {
      RouteRequest r;
      r.waypoints = {routes % 2 == 0 ? Waypoint{0.5, 0.0, 0.0} : Waypoint{0.0, 0.0, M_PI}};
      auto reply = client.request(r, 10.0);
      if (!reply || !reply->accepted) {
        error = reply ? "route rejected: " + reply->reason : "no reply to the route";
        break;
      }
      ++routes;
      bool ended = false;
      while (!ended && std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() < walk_s) {
        for (const WalkingStatusMsg& m : client.takeWalkingStatus()) {
          if (m.status == walking_status::kCompleted) ended = true;
          if (m.status == walking_status::kFell) {
            ++falls;
            error = "fell: " + m.detail;
          }
          if (m.status == walking_status::kFailed) ++failed;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
    }
    const LoopStats s1 = server.loopStats();
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    server.stop();
    const LoopStats all = server.loopStats();
    if (!error.empty()) std::fprintf(stderr, "RealtimeWalk: %s\n", error.c_str());
    const double cycles = double(s1.cycles - s0.cycles), overruns = double(s1.overruns - s0.overruns);
    state.counters["walk_s"] = wall_s;
    state.counters["cycles"] = cycles;
    state.counters["overruns"] = overruns;
    state.counters["overrun_pct"] = cycles > 0 ? 100.0 * overruns / cycles : 0.0;
    state.counters["jitter_p50_us"] = 1e6 * all.jitter_p50_s;
    state.counters["jitter_p99_us"] = 1e6 * all.jitter_p99_s;
    state.counters["jitter_max_us"] = 1e6 * all.jitter_max_s;
    state.counters["work_p50_us"] = 1e6 * all.work_p50_s;
    state.counters["work_p99_us"] = 1e6 * all.work_p99_s;
    state.counters["routes"] = routes;
    state.counters["falls"] = falls;
    state.counters["replan_failures"] = failed;
    state.counters["load_avg_1min"] = loadAverage1min();
    std::fprintf(stderr, "RealtimeWalk: %.1f s, %s\n", wall_s, all.summary().c_str());
  }
}
BENCHMARK(BM_RealtimeWalk)->ArgName("can")->Arg(0)->Arg(1)->UseRealTime()->Unit(benchmark::kSecond)->Iterations(1);

}  // namespace
