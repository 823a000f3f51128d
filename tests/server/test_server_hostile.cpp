// The server under broken and hostile clients (issue 18): bounded work, replies that never wait
// on a client, control bound to the DDS identity that took it, liveliness of the server's
// writers, and the smaller ones (world bound, over-long client ids, idle lockstep, counters,
// the paused status). Loopback only; every wait is bounded.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <dds/dds.h>
#include <sys/resource.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "server_test_helpers.hpp"
#include "walk/server/dds_take.hpp"
#include "walk/server/server_process.hpp"
#include "walk/server/topics.hpp"

namespace walk::server::test {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

std::string readText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string cliExecutable() { return std::string(WALK_BINARY_DIR) + "/clients/walk_cli/walk-cli"; }

RouteRequest routeTo(double x, double y, double yaw, double step_length_m = 0.0) {
  RouteRequest r;
  r.waypoints.push_back({x, y, yaw});
  r.step_length_m = step_length_m;
  return r;
}

// ---- 1. bounded work ---------------------------------------------------------------------------

TEST(ServerHostile, TinyStepIsRefusedAtOnceAndAValidRouteIsStillServed) {
  for (ClockMode clock : {ClockMode::lockstep, ClockMode::realtime}) {
    SCOPED_TRACE(clockModeName(clock));
    const ServerOptions options = testServerOptions("tinystep", clock);
    Server server(options);
    server.start();
    auto client = connect(options, "stepper");
    const auto t0 = Clock::now();
    auto tiny = client->request(routeTo(0.3, 0.0, 0.0, 1e-9), 10.0);
    const double refuse_s = secondsSince(t0);
    ASSERT_TRUE(tiny) << "no reply to the 1e-9 m step route within 10 s";
    EXPECT_FALSE(tiny->accepted);
    EXPECT_THAT(tiny->reason, HasSubstr("step_length is 1e-09 m, below the smallest step of"));
    std::printf("[ %s ] 1e-9 m step refused after %.1f ms: %s\n", clockModeName(clock), 1e3 * refuse_s, tiny->reason.c_str());
    // A route that would need more footsteps than the limit, with a step above the smallest.
    auto far = client->request(routeTo(90.0, 0.0, 0.0, 1.01 * server.limits().min_step_length_m), 10.0);
    ASSERT_TRUE(far);
    EXPECT_FALSE(far->accepted);
    EXPECT_THAT(far->reason, HasSubstr("more than the limit of 1000"));
    std::printf("[ %s ] %s\n", clockModeName(clock), far->reason.c_str());
    // The next valid route is served as usual.
    const auto t1 = Clock::now();
    auto valid = client->request(routeTo(0.3, 0.0, 0.0), 10.0);
    const double valid_s = secondsSince(t1);
    ASSERT_TRUE(valid) << "no reply to a valid route within 10 s";
    EXPECT_TRUE(valid->accepted) << valid->reason;
    std::printf("[ %s ] valid route replied after %.1f ms\n", clockModeName(clock), 1e3 * valid_s);
    WalkWatch watch;
    EXPECT_TRUE(watch.until(*client, [&] { return watch.saw(walking_status::kStarted); }, 10.0)) << watch.describe();
    server.stop();
  }
}

TEST(ServerHostile, NewerRequestAndAbortPreemptAPlanInFlight) {
  const ServerOptions options = testServerOptions("preempt", ClockMode::realtime);
  Server server(options);
  server.start();
  auto client = connect(options, "preempter");
  // A long route, then at once a short one: the first is superseded (in flight or pending).
  Request first = routeTo(1.5, 0.5, 1.0), second = routeTo(0.3, 0.0, 0.0);
  const std::uint64_t s1 = client->send(first), s2 = client->send(second);
  auto r1 = client->waitReply(s1, 10.0), r2 = client->waitReply(s2, 10.0);
  ASSERT_TRUE(r1);
  ASSERT_TRUE(r2);
  EXPECT_FALSE(r1->accepted);
  EXPECT_THAT(r1->reason, HasSubstr("superseded by a newer request"));
  EXPECT_TRUE(r2->accepted) << r2->reason;
  std::printf("[ preempt ] first route: %s\n", r1->reason.c_str());
  ASSERT_TRUE(client->request(commandRequest(command::kAbort), 5.0));
  WalkWatch watch;
  ASSERT_TRUE(watch.until(*client, [&] { return watch.saw(walking_status::kAborted); }, 20.0)) << watch.describe();
  // A route and at once an abort: the route never walks.
  Request route = routeTo(1.0, 0.0, 0.0), abort = commandRequest(command::kAbort);
  const std::uint64_t sr = client->send(route), sa = client->send(abort);
  auto rr = client->waitReply(sr, 10.0), ra = client->waitReply(sa, 10.0);
  ASSERT_TRUE(rr);
  ASSERT_TRUE(ra);
  EXPECT_TRUE(ra->accepted) << ra->reason;
  EXPECT_FALSE(rr->accepted);
  EXPECT_THAT(rr->reason, HasSubstr("aborted"));
  std::printf("[ preempt ] route then abort: %s\n", rr->reason.c_str());
  server.stop();
}

TEST(ServerHostile, RobotDerivedLimitsNameTheLimit) {
  const ServerOptions options = testServerOptions("bounds");
  Server server(options);
  const ValidationLimits& L = server.limits();
  // The small robot: default step 0.25 x leg length, the smallest 0.1 x that.
  EXPECT_GT(L.default_step_length_m, 0.03);
  EXPECT_LT(L.default_step_length_m, 0.08);
  EXPECT_NEAR(L.min_step_length_m, 0.1 * L.default_step_length_m, 1e-12);
  EXPECT_LT(L.max_object_size_m, 100.0);
  server.start();
  auto client = connect(options, "builder");
  TerrainEditRequest box;
  box.object_id = "huge";
  box.center_m = {0.0, 0.0, 0.0};
  box.size_m = {100.0, 100.0, 1.0};  // centred on the robot
  auto r = client->request(box, 5.0);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->accepted);
  EXPECT_THAT(r->reason, HasSubstr("more than the largest terrain object of"));
  std::printf("[ limits ] %s\n", r->reason.c_str());
  box.size_m = {0.5, 0.5, 0.1};
  box.center_m = {99.9, 0.0, 0.05};
  r = client->request(box, 5.0);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->accepted);
  EXPECT_THAT(r->reason, HasSubstr("outside the world bound of +-100 m"));
  std::printf("[ limits ] %s\n", r->reason.c_str());
  box.center_m = {0.0, 0.0, 50.0};
  r = client->request(box, 5.0);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->accepted);
  EXPECT_THAT(r->reason, HasSubstr("outside the world bound of +-10 m"));
  box.center_m = {1.0, 0.0, 0.05};
  r = client->request(box, 5.0);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->accepted) << r->reason;
  // Moves add up: each delta is in range, the object they lead to must stay inside the bound.
  TerrainEditRequest move;
  move.object_id = "huge";
  move.action = terrain_action::kMove;
  move.delta_m = {99.5, 0.0, 0.0};
  r = client->request(move, 5.0);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->accepted);
  EXPECT_THAT(r->reason, HasSubstr("object 'huge' would reach x = "));
  EXPECT_THAT(r->reason, HasSubstr("outside the world bound of +-100 m"));
  std::printf("[ limits ] %s\n", r->reason.c_str());
  move.delta_m = {0.1, 0.0, 0.0};
  r = client->request(move, 5.0);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->accepted) << r->reason;
  auto state = client->latestState(5.0);
  ASSERT_TRUE(state);
  EXPECT_GT(state->X_WPelvis.p.z(), 0.1);
  server.stop();
}

TEST(ServerHostile, OverLongClientIdIsRefusedWithTheIdInFull) {
  const ServerOptions options = testServerOptions("longid");
  Server server(options);
  server.start();
  const std::string id(100, 'k');
  auto client = connect(options, id);
  auto r = client->request(commandRequest(command::kPing), 5.0);
  ASSERT_TRUE(r) << "the refusal did not reach the client: its id came back changed";
  EXPECT_FALSE(r->accepted);
  EXPECT_EQ(r->client_id, id);
  EXPECT_EQ(r->reason, "header.client_id has 100 characters, more than the limit of 64");
  server.stop();
}

// ---- 2. a dead client does not stall anyone ------------------------------------------------------

// A walk-cli that watches the robot (its readers matched, state arriving), killed -9: its reliable
// reply and status readers stay matched until its lease expires and never acknowledge again.
std::unique_ptr<ServerProcess> deadClient(const ServerOptions& options, const std::string& out) {
  auto cli = std::make_unique<ServerProcess>(
      cliExecutable(),
      std::vector<std::string>{"--robot", options.robot, "--domain", std::to_string(options.domain_id), "--client-id",
                               "victim", "watch", "--seconds", "60"},
      out);
  const auto t0 = Clock::now();
  while (secondsSince(t0) < 10.0 && readText(out).find("standing") == std::string::npos)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  EXPECT_NE(readText(out).find("standing"), std::string::npos) << "walk-cli watch saw no state: " << readText(out);
  cli->kill(SIGKILL);
  while (cli->alive()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  return cli;
}

TEST(ServerHostile, DeadClientDoesNotBlockRepliesOrState) {
  ServerOptions options = testServerOptions("deadclient", ClockMode::realtime);
  options.client_rate_hz = 0.0;  // the burst exercises the whole request path
  Server server(options);
  server.start();
  auto client = connect(options, "burster");
  const std::string out = ::testing::TempDir() + "/dead_client_" + options.robot + ".txt";
  auto dead = deadClient(options, out);

  // The state as a client sees it: its own participant and thread, a best-effort reader with a
  // history of 64 (no sample is lost to a slow take), taken every 0.5 ms.
  std::atomic<bool> stop_watch{false};
  std::atomic<std::size_t> states{0};
  std::atomic<double> window_s{0.0};
  std::thread watcher([&] {
    const dds_entity_t pp = dds_create_participant(options.domain_id, nullptr, nullptr);
    const dds_entity_t topic = dds_create_topic(pp, &walk_msg_dds__RobotState__desc,
                                                topics::name(options.robot, topics::kState).c_str(), nullptr, nullptr);
    dds_qos_t* q = topics::stateQos();
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 64);
    const dds_entity_t reader = dds_create_reader(pp, topic, q, nullptr);
    dds_delete_qos(q);
    std::size_t n = 0;
    const auto t_match = Clock::now();
    while (n == 0 && secondsSince(t_match) < 5.0) {
      takeAll<walk_msg_dds__RobotState_>(reader, [&](const walk_msg_dds__RobotState_&) { ++n; });
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    n = 0;
    const auto t0 = Clock::now();
    while (!stop_watch.load()) {
      takeAll<walk_msg_dds__RobotState_>(reader, [&](const walk_msg_dds__RobotState_&) { ++n; });
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    states = n;
    window_s = secondsSince(t0);
    dds_delete(pp);
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  const std::uint64_t published0 = server.counters().states_published.load();
  const auto t0 = Clock::now();
  constexpr int kBurst = 20000;
  for (int i = 0; i < kBurst; ++i) {
    Request ping = commandRequest(command::kPing);
    ASSERT_NE(client->send(ping), 0u);
    if (i % 256 == 0) client->pollReplies();
  }
  while (client->repliesReceived() < std::size_t(kBurst) && secondsSince(t0) < 8.0) {
    client->pollReplies();
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const double burst_s = secondsSince(t0);
  while (secondsSince(t0) < 2.0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  const double published_hz = (server.counters().states_published.load() - published0) / secondsSince(t0);
  stop_watch = true;
  watcher.join();
  const double state_hz = states.load() / window_s.load();
  const LoopStats loop = server.loopStats();
  std::printf("[ dead client ] %zu of %d replies in %.2f s; state received %.1f Hz over %.2f s (published %.1f Hz); "
              "loop overruns %.2f %%\n",
              client->repliesReceived(), kBurst, burst_s, state_hz, window_s.load(), published_hz, 100.0 * loop.overrun_fraction);
  const ServerCounters& c = server.counters();
  std::printf("[ dead client ] server: requests %llu, accepted %llu, busy %llu, failed writes %llu; client ignored %llu\n",
              (unsigned long long)c.requests.load(), (unsigned long long)c.accepted.load(),
              (unsigned long long)c.rejected_busy.load(), (unsigned long long)c.replies_failed.load(),
              (unsigned long long)client->foreignSamplesIgnored());
  EXPECT_EQ(client->repliesReceived(), std::size_t(kBurst));
  EXPECT_GE(state_hz, 0.9 * options.state_rate_hz);
  EXPECT_EQ(server.counters().replies_failed.load(), 0u);
  auto ping = client->request(commandRequest(command::kPing), 2.0);
  ASSERT_TRUE(ping);
  EXPECT_TRUE(ping->accepted);
  server.stop();
}

TEST(ServerHostile, PerClientRateLimitRefusesWithAReason) {
  ServerOptions options = testServerOptions("ratelimit");
  options.client_rate_hz = 50.0;
  options.client_burst = 100.0;
  Server server(options);
  server.start();
  auto client = connect(options, "flooder");
  auto other = connect(options, "polite");
  constexpr int kN = 400;
  std::uint64_t last = 0;
  for (int i = 0; i < kN; ++i) {
    Request ping = commandRequest(command::kPing);
    last = client->send(ping);
    ASSERT_NE(last, 0u);
  }
  const auto t0 = Clock::now();
  while (client->repliesReceived() < std::size_t(kN) && secondsSince(t0) < 10.0) {
    client->pollReplies();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  EXPECT_EQ(client->repliesReceived(), std::size_t(kN));
  EXPECT_GE(server.counters().rejected_rate.load(), std::uint64_t(kN - 100 - 50));
  // The last one was refused by the limit, naming it; another client is not limited.
  auto r = client->waitReply(last, 0.1);
  ASSERT_TRUE(r);
  EXPECT_FALSE(r->accepted);
  EXPECT_THAT(r->reason, HasSubstr("rate limit: more than 50 requests/s (burst 100)"));
  auto o = other->request(commandRequest(command::kPing), 5.0);
  ASSERT_TRUE(o);
  EXPECT_TRUE(o->accepted) << o->reason;
  server.stop();
}

// ---- 3. control bound to the DDS identity --------------------------------------------------------

TEST(ServerHostile, SpoofedClientIdCannotRouteReleaseOrTakeControl) {
  const ServerOptions options = testServerOptions("spoof");
  Server server(options);
  server.start();
  auto alice = connect(options, "alice");
  auto mallory = connect(options, "alice");  // the same id text from another participant
  auto take = alice->request(commandRequest(command::kTakeControl), 5.0);
  ASSERT_TRUE(take);
  ASSERT_TRUE(take->accepted);
  auto route = mallory->request(routeTo(0.3, 0.0, 0.0), 5.0);
  ASSERT_TRUE(route);
  EXPECT_FALSE(route->accepted);
  EXPECT_THAT(route->reason, HasSubstr("another client holds control"));
  auto release = mallory->request(commandRequest(command::kReleaseControl), 5.0);
  ASSERT_TRUE(release);
  EXPECT_FALSE(release->accepted);
  auto steal = mallory->request(commandRequest(command::kTakeControl), 5.0);
  ASSERT_TRUE(steal);
  EXPECT_FALSE(steal->accepted);
  // Alice still holds control and walks.
  auto own = alice->request(routeTo(0.3, 0.0, 0.0), 5.0);
  ASSERT_TRUE(own);
  EXPECT_TRUE(own->accepted) << own->reason;
  // A refusal does not name the holder.
  auto bob = connect(options, "bob");
  auto refused = bob->request(commandRequest(command::kAbort), 5.0);
  ASSERT_TRUE(refused);
  EXPECT_FALSE(refused->accepted);
  EXPECT_THAT(refused->reason, Not(HasSubstr("alice")));
  server.stop();
}

TEST(ServerHostile, ClientIgnoresStatusFromAParticipantThatIsNotTheServer) {
  const ServerOptions options = testServerOptions("forged");
  Server server(options);
  server.start();
  auto client = connect(options, "victim");
  ASSERT_NE(client->serverParticipant(), 0u);
  // A foreign participant publishes "fell" on the walking status and a reply to the client's next seq.
  const dds_entity_t participant = dds_create_participant(options.domain_id, nullptr, nullptr);
  ASSERT_GT(participant, 0);
  dds_qos_t* q = topics::statusQos();
  const dds_entity_t t_walk = dds_create_topic(participant, &walk_msg_dds__WalkingStatus__desc,
                                               topics::name(options.robot, topics::kWalkingStatus).c_str(), nullptr, nullptr);
  const dds_entity_t w_walk = dds_create_writer(participant, t_walk, q, nullptr);
  dds_delete_qos(q);
  q = topics::replyQos();
  const dds_entity_t t_reply = dds_create_topic(participant, &walk_msg_dds__Reply__desc,
                                                topics::name(options.robot, topics::kReply).c_str(), nullptr, nullptr);
  const dds_entity_t w_reply = dds_create_writer(participant, t_reply, q, nullptr);
  dds_delete_qos(q);
  ASSERT_GT(w_walk, 0);
  ASSERT_GT(w_reply, 0);
  for (int i = 0; i < 200; ++i) {
    dds_publication_matched_status_t m{};
    dds_get_publication_matched_status(w_walk, &m);
    if (m.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  char fell_text[] = "fell: forged";
  walk_msg_dds__WalkingStatus_ fell{};
  fell.status = walking_status::kFell;
  fell.detail = fell_text;
  ASSERT_EQ(dds_write(w_walk, &fell), DDS_RETCODE_OK);
  char id[] = "victim", reason[] = "forged refusal";
  char no_holder[] = "";
  walk_msg_dds__Reply_ forged{id, 1, 4, false, reason, 0.0, no_holder};
  ASSERT_EQ(dds_write(w_reply, &forged), DDS_RETCODE_OK);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  for (const auto& w : client->takeWalkingStatus()) EXPECT_NE(w.status, walking_status::kFell) << w.detail;
  // The real reply to seq 1 (a ping) arrives; the forged one is ignored.
  auto ping = client->request(commandRequest(command::kPing), 5.0);
  ASSERT_TRUE(ping);
  EXPECT_TRUE(ping->accepted) << ping->reason;
  EXPECT_GE(client->foreignSamplesIgnored(), 2u);
  dds_delete(participant);
  server.stop();
}

// ---- 4. a dead server is seen within 1.5 s -------------------------------------------------------

TEST(ServerHostile, KilledServerIsDetectedWithinOneAndAHalfSeconds) {
  const std::string robot = uniqueRobotName("killedserver");
  const std::uint32_t domain = testDomainId();
  const std::string server_out = ::testing::TempDir() + "/killed_server_" + robot + ".txt";
  ServerProcess server(defaultServerExecutable(""), {"--robot", robot, "--domain", std::to_string(domain), "--clock", "realtime"},
                       server_out);
  ClientOptions co;
  co.robot = robot;
  co.domain_id = domain;
  co.client_id = "observer";
  Client client(co);
  ASSERT_TRUE(client.waitForServer(30.0)) << readText(server_out);
  ASSERT_TRUE(client.latestState(10.0));
  const auto t_alive = Clock::now();
  while (!client.serverAlive() && secondsSince(t_alive) < 5.0) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  ASSERT_TRUE(client.serverAlive());
  const std::string cli_out = ::testing::TempDir() + "/killed_server_cli_" + robot + ".txt";
  ServerProcess cli(cliExecutable(),
                    {"--robot", robot, "--domain", std::to_string(domain), "--client-id", "cli", "watch", "--seconds", "30"},
                    cli_out);
  const auto t_cli = Clock::now();
  while (secondsSince(t_cli) < 10.0 && readText(cli_out).find("standing") == std::string::npos)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  ASSERT_NE(readText(cli_out).find("standing"), std::string::npos) << readText(cli_out);

  server.kill(SIGKILL);
  const auto t_kill = Clock::now();
  double client_s = -1.0, cli_s = -1.0;
  while (secondsSince(t_kill) < 5.0 && (client_s < 0 || cli_s < 0)) {
    if (client_s < 0 && !client.serverAlive()) client_s = secondsSince(t_kill);
    if (cli_s < 0 && !cli.alive()) cli_s = secondsSince(t_kill);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  std::printf("[ killed server ] client saw it gone after %.3f s, walk-cli exited after %.3f s\n", client_s, cli_s);
  EXPECT_GE(client_s, 0.0) << "the client still sees the server alive 5 s after kill -9";
  EXPECT_LE(client_s, 1.5);
  EXPECT_GE(cli_s, 0.0) << "walk-cli still runs 5 s after the server was killed";
  EXPECT_LE(cli_s, 1.5);
  EXPECT_EQ(cli.stop(), 3);
  EXPECT_THAT(readText(cli_out), HasSubstr("the server is gone"));
}

// ---- 5. idle lockstep, counters, paused status ------------------------------------------------

double processCpuSeconds() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return u.ru_utime.tv_sec + u.ru_stime.tv_sec + 1e-6 * (u.ru_utime.tv_usec + u.ru_stime.tv_usec);
}

TEST(ServerHostile, IdleLockstepServerWaitsInsteadOfSpinning) {
  const ServerOptions options = testServerOptions("idle");
  Server server(options);
  server.start();
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  const double cpu0 = processCpuSeconds();
  const auto t0 = Clock::now();
  std::this_thread::sleep_for(std::chrono::seconds(2));
  const double cpu_fraction = (processCpuSeconds() - cpu0) / secondsSince(t0);
  std::printf("[ idle lockstep ] %.1f %% of a core, %llu cycles\n", 100.0 * cpu_fraction,
              static_cast<unsigned long long>(server.cycles()));
  EXPECT_LT(cpu_fraction, 0.5) << "an idle lockstep server spins";
  // Still answers, and walks at full speed.
  auto client = connect(options, "waker");
  auto r = client->request(routeTo(0.3, 0.0, 0.0), 10.0);
  ASSERT_TRUE(r);
  EXPECT_TRUE(r->accepted) << r->reason;
  WalkWatch watch;
  EXPECT_TRUE(watch.until(*client, [&] { return watch.ended(); }, 60.0)) << watch.describe();
  EXPECT_TRUE(watch.saw(walking_status::kCompleted)) << watch.describe();
  server.stop();
}

TEST(ServerHostile, PausedStatusCarriesTheWalksProgressAndResumeItsPlanId) {
  const ServerOptions options = testServerOptions("pauseprogress");
  Server server(options);
  server.start();
  auto client = connect(options, "walker");
  auto r = client->request(routeTo(0.6, 0.0, 0.0), 10.0);
  ASSERT_TRUE(r);
  ASSERT_TRUE(r->accepted) << r->reason;
  WalkWatch watch;
  ASSERT_TRUE(watch.until(*client, [&] { return watch.completedSteps() >= 2; }, 30.0)) << watch.describe();
  std::uint64_t plan = 0;
  int total = 0;
  for (const auto& w : watch.walking)
    if (w.status == walking_status::kStarted) {
      plan = w.plan_id;
      total = w.steps_total;
    }
  ASSERT_GT(plan, 0u);
  ASSERT_GT(total, 4);
  auto p = client->request(commandRequest(command::kPause), 5.0);
  ASSERT_TRUE(p);
  ASSERT_TRUE(p->accepted) << p->reason;
  ASSERT_TRUE(watch.until(*client, [&] { return watch.saw(walking_status::kPaused); }, 30.0)) << watch.describe();
  const WalkingStatusMsg* paused = nullptr;
  for (const auto& w : watch.walking)
    if (w.status == walking_status::kPaused) paused = &w;
  ASSERT_NE(paused, nullptr);
  EXPECT_EQ(paused->plan_id, plan);
  EXPECT_EQ(paused->steps_total, total);
  EXPECT_GE(paused->steps_completed, 2);
  EXPECT_LT(paused->steps_completed, total);
  const int done_at_pause = paused->steps_completed;
  auto res = client->request(commandRequest(command::kResume), 5.0);
  ASSERT_TRUE(res);
  ASSERT_TRUE(res->accepted) << res->reason;
  ASSERT_TRUE(watch.until(*client, [&] { return watch.saw(walking_status::kResumed); }, 10.0)) << watch.describe();
  for (const auto& w : watch.walking)
    if (w.status == walking_status::kResumed) {
      EXPECT_EQ(w.plan_id, plan) << w.detail;
    }
  std::printf("[ pause ] plan %llu paused at %d/%d steps\n", static_cast<unsigned long long>(plan), done_at_pause, total);
  server.stop();
}

TEST(ServerHostile, CountersCountDeferredRepliesAsAccepted) {
  const ServerOptions options = testServerOptions("counters", ClockMode::realtime);
  Server server(options);
  server.start();
  auto client = connect(options, "counter");
  auto r = client->request(routeTo(0.3, 0.0, 0.0), 10.0);  // real time: the reply is deferred to the plan
  ASSERT_TRUE(r);
  ASSERT_TRUE(r->accepted) << r->reason;
  auto bad = client->request(routeTo(0.3, 0.0, 0.0, 1e-9), 5.0);
  ASSERT_TRUE(bad);
  EXPECT_FALSE(bad->accepted);
  server.stop();
  EXPECT_EQ(server.counters().requests.load(), 2u);
  EXPECT_EQ(server.counters().accepted.load(), 1u);
  EXPECT_EQ(server.counters().rejected_invalid.load(), 1u);
}

}  // namespace
}  // namespace walk::server::test
