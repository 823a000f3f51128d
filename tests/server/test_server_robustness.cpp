// The server survives hostile input: >= 100,000 random requests of every request type (valid and
// invalid fields) and >= 100,000 samples that are not requests at all (random bytes: a foreign
// type published under each request topic's name and type name), seeded and bounded; it still
// answers afterwards and walks a route, and its resident memory growth is reported.
#include <gtest/gtest.h>

#include <dds/dds.h>

#include <malloc.h>
#include <unistd.h>

#include <fstream>
#include <random>
#include <thread>

#include "server_test_helpers.hpp"
#include "walk/server/topics.hpp"
#include "walk_test_msgs.h"

namespace walk::server::test {
namespace {

// A random request of any kind; about half are malformed in some field.
Request randomRequest(std::mt19937& rng) {
  std::uniform_int_distribution<int> kind(0, 4), small(0, 9), byte(0, 255);
  std::uniform_real_distribution<double> coord(-2.0, 2.0), any(-1e6, 1e6);
  auto weird = [&](double normal) {
    switch (small(rng)) {
      case 0: return std::numeric_limits<double>::quiet_NaN();
      case 1: return std::numeric_limits<double>::infinity();
      case 2: return any(rng);
      default: return normal;
    }
  };
  switch (kind(rng)) {
    case 0: {
      LoadScenarioRequest r;
      // Unknown names and broken inline YAML (a valid load rebuilds the world: kept rare).
      if (small(rng) < 5) r.name = "fuzz_" + std::to_string(byte(rng));
      else r.yaml = "terrain: [{id: " + std::to_string(byte(rng)) + ", type: box, center: [" + std::to_string(any(rng)) + "]}";
      return r;
    }
    case 1: {
      RouteRequest r;
      const int n = small(rng) == 0 ? 2000 : small(rng);
      for (int i = 0; i < n; ++i) r.waypoints.push_back({weird(coord(rng)), weird(coord(rng)), weird(0.0)});
      r.execution_mode = static_cast<std::uint8_t>(small(rng) < 8 ? small(rng) % 2 : byte(rng));
      r.step_length_m = weird(0.0);
      return r;
    }
    case 2: {
      FootstepRequest r;
      const int n = small(rng) == 0 ? 10000 : small(rng) + 1;
      for (int i = 0; i < n; ++i) {
        Footstep f;
        f.side = static_cast<std::uint8_t>(small(rng) < 9 ? i % 2 : byte(rng));
        f.p_WSole = {weird(coord(rng)), weird(coord(rng)), weird(0.0)};
        f.swing_time_s = weird(0.0);
        r.steps.push_back(f);
      }
      r.execution_mode = static_cast<std::uint8_t>(small(rng) < 8 ? small(rng) % 2 : byte(rng));
      return r;
    }
    case 3: {
      TerrainEditRequest r;
      r.action = static_cast<std::uint8_t>(small(rng) < 8 ? small(rng) % 3 : byte(rng));
      r.object_id = small(rng) == 0 ? "" : "obj" + std::to_string(small(rng));
      r.object_type = static_cast<std::uint8_t>(small(rng) % 4);
      r.center_m = {weird(coord(rng)), weird(coord(rng)), weird(-0.5)};
      r.size_m = {weird(0.1), weird(0.1), weird(0.01)};
      r.delta_m = {weird(0.0), weird(0.0), weird(0.0)};
      r.height_end_m = weird(0.01);
      return r;
    }
    default: {
      CommandRequest r;
      r.command = static_cast<std::uint8_t>(small(rng) < 8 ? small(rng) % 6 : byte(rng));
      return r;
    }
  }
}

// Resident set size of this process [MiB] (/proc/self/statm).
double residentMiB() {
  std::ifstream f("/proc/self/statm");
  long pages_total = 0, pages_resident = 0;
  f >> pages_total >> pages_resident;
  return pages_resident * static_cast<double>(sysconf(_SC_PAGESIZE)) / (1024.0 * 1024.0);
}

// After the fuzzing: the server still plans and walks a short route to its end.
void expectWalksARoute(Client& client) {
  RouteRequest route;
  route.waypoints.push_back({0.3, 0.0, 0.0});
  auto r = client.request(route, 10.0);
  ASSERT_TRUE(r) << "no reply to a route after the fuzzing";
  ASSERT_TRUE(r->accepted) << r->reason;
  WalkWatch watch;
  EXPECT_TRUE(watch.until(client, [&] { return watch.ended(); }, 60.0)) << watch.describe();
  EXPECT_TRUE(watch.saw(walking_status::kCompleted)) << watch.describe();
}

TEST(ServerRobustness, SurvivesOneHundredThousandRandomRequests) {
  ServerOptions options = testServerOptions("fuzz");
  options.client_rate_hz = 0.0;  // every request reaches validation
  Server server(options);
  server.start();
  auto client = connect(options, "fuzzer");
  const double rss0 = residentMiB();
  std::mt19937 rng(12345);
  constexpr int kRequests = 100000, kWindow = 256;
  int sent = 0;
  std::uint64_t last_seq = 0;
  while (sent < kRequests) {
    // Keep at most kWindow requests without a reply.
    while (sent < kRequests && sent - static_cast<int>(client->repliesReceived()) < kWindow) {
      Request r = randomRequest(rng);
      last_seq = client->send(r);
      ASSERT_NE(last_seq, 0u);
      ++sent;
    }
    client->pollReplies();
    if (sent - static_cast<int>(client->repliesReceived()) >= kWindow) std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  // Every request is answered.
  for (int i = 0; i < 3000 && static_cast<int>(client->repliesReceived()) < kRequests; ++i) {
    client->pollReplies();
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  EXPECT_EQ(static_cast<int>(client->repliesReceived()), kRequests);
  EXPECT_EQ(server.counters().requests.load(), std::uint64_t(kRequests));
  EXPECT_GT(server.counters().rejected_invalid.load(), std::uint64_t(kRequests / 4));
  // Still alive and answering.
  auto ping = client->request(commandRequest(command::kPing), 5.0);
  ASSERT_TRUE(ping);
  EXPECT_TRUE(ping->accepted);
  EXPECT_TRUE(client->latestState(5.0));
  const double rss1 = residentMiB();
  malloc_trim(0);  // what the allocator keeps of freed memory is given back: the rest is in use
  const double rss2 = residentMiB();
  std::printf("[ fuzz ] %d random requests: RSS %.1f -> %.1f MiB (%+.1f MiB), %.1f MiB after malloc_trim (%+.1f MiB)\n",
              kRequests, rss0, rss1, rss1 - rss0, rss2, rss2 - rss0);
  // Abort whatever the fuzzing started, put the robot back at its start, then walk.
  ASSERT_TRUE(client->request(commandRequest(command::kAbort), 5.0));
  LoadScenarioRequest reset;
  reset.reset = true;
  auto rr = client->request(reset, 10.0);
  ASSERT_TRUE(rr);
  ASSERT_TRUE(rr->accepted) << rr->reason;
  expectWalksARoute(*client);
  server.stop();
}

// A descriptor of the foreign type that claims a request's type name and carries no XTypes type
// information, so that it matches the request readers by name.
dds_topic_descriptor_t impostor(const dds_topic_descriptor_t& foreign, const char* type_name) {
  return dds_topic_descriptor_t{foreign.m_size, foreign.m_align, foreign.m_flagset & ~DDS_TOPIC_XTYPES_METADATA,
                                foreign.m_nkeys, type_name, foreign.m_keys, foreign.m_nops, foreign.m_ops, foreign.m_meta,
                                {nullptr, 0}, {nullptr, 0}, foreign.restrict_data_representation};
}

TEST(ServerRobustness, GarbageAndForeignSamplesOnRequestTopics) {
  ServerOptions options = testServerOptions("junk");
  options.client_rate_hz = 0.0;
  Server server(options);
  server.start();
  auto client = connect(options, "honest");
  const double rss0 = residentMiB();

  const dds_entity_t participant = dds_create_participant(options.domain_id, nullptr, nullptr);
  ASSERT_GT(participant, 0);
  // Random bytes under every request type's name, and random text under the command's.
  const std::pair<const char*, const char*> requests[5] = {
      {"walk::msg::dds_::LoadScenario_", topics::kScenarioRequest},
      {"walk::msg::dds_::Route_", topics::kRouteRequest},
      {"walk::msg::dds_::FootstepDataList_", topics::kFootstepRequest},
      {"walk::msg::dds_::TerrainEdit_", topics::kTerrainRequest},
      {"walk::msg::dds_::Command_", topics::kCommandRequest}};
  std::vector<dds_topic_descriptor_t> descs;
  descs.reserve(6);
  for (const auto& [type, topic] : requests) descs.push_back(impostor(walktest_Junk__desc, type));
  descs.push_back(impostor(walktest_JunkString__desc, "walk::msg::dds_::Command_"));
  dds_qos_t* qos = topics::requestQos();
  std::vector<dds_entity_t> writers;
  for (std::size_t i = 0; i < 5; ++i) {
    const dds_entity_t t = dds_create_topic(participant, &descs[i], topics::name(options.robot, requests[i].second).c_str(),
                                            nullptr, nullptr);
    ASSERT_GT(t, 0) << requests[i].first << ": " << dds_strretcode(t);
    writers.push_back(dds_create_writer(participant, t, qos, nullptr));
    ASSERT_GT(writers.back(), 0);
  }
  // A second participant for the string impostor (a topic name has one type per participant).
  const dds_entity_t participant2 = dds_create_participant(options.domain_id, nullptr, nullptr);
  ASSERT_GT(participant2, 0);
  const dds_entity_t t_cmd = dds_create_topic(participant2, &descs[5],
                                              topics::name(options.robot, topics::kCommandRequest).c_str(), nullptr, nullptr);
  ASSERT_GT(t_cmd, 0) << dds_strretcode(t_cmd);
  const dds_entity_t w_cmd = dds_create_writer(participant2, t_cmd, qos, nullptr);
  ASSERT_GT(w_cmd, 0);
  // A foreign type under a request topic's name but its own type name.
  const dds_entity_t t_other = dds_create_topic(participant2, &walktest_Junk__desc,
                                                topics::name(options.robot, topics::kRouteRequest).c_str(), nullptr, nullptr);
  ASSERT_GT(t_other, 0) << dds_strretcode(t_other);
  const dds_entity_t w_other = dds_create_writer(participant2, t_other, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(w_other, 0);
  for (int i = 0; i < 300; ++i) {
    dds_publication_matched_status_t m{};
    dds_get_publication_matched_status(writers[4], &m);
    if (m.current_count > 0) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }

  const std::uint64_t logged0 = ddsLogLinesSeen(), suppressed0 = ddsLogLinesSuppressed();
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 400);
  std::vector<unsigned char> bytes;
  std::string text;
  constexpr int kSamples = 100000;
  for (int i = 0; i < kSamples; ++i) {
    bytes.resize(static_cast<std::size_t>(length(rng)));
    for (auto& b : bytes) b = static_cast<unsigned char>(byte(rng));
    walktest_Junk_ junk{};
    junk.bytes._length = junk.bytes._maximum = static_cast<uint32_t>(bytes.size());
    junk.bytes._buffer = bytes.data();
    junk.bytes._release = false;
    EXPECT_GE(dds_write(writers[static_cast<std::size_t>(i % 5)], &junk), 0);
    if (i % 10 == 0) {
      EXPECT_GE(dds_write(w_other, &junk), 0);
    }
    if (i % 10 == 5) {
      text.assign(static_cast<std::size_t>(length(rng) % 80), 'x');
      for (auto& c : text) c = static_cast<char>(1 + byte(rng) % 126);
      walktest_JunkString_ js{const_cast<char*>(text.c_str()), static_cast<unsigned long long>(rng())};
      EXPECT_GE(dds_write(w_cmd, &js), 0);
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  // The server still runs and answers.
  auto ping = client->request(commandRequest(command::kPing), 10.0);
  ASSERT_TRUE(ping);
  EXPECT_TRUE(ping->accepted);
  const auto before = server.cycles();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_GT(server.cycles(), before);
  // Whatever of the junk decoded as a request was rejected with a reason, never accepted.
  EXPECT_EQ(server.counters().accepted.load(), 1u);  // the ping
  // Cyclone's complaints about the junk are rate limited: a count per interval, not a line each.
  const std::uint64_t logged = ddsLogLinesSeen() - logged0, suppressed = ddsLogLinesSuppressed() - suppressed0;
  const double rss1 = residentMiB();
  std::printf("[ junk ] %d random-byte samples: %llu DDS log lines, %llu of them suppressed; RSS %.1f -> %.1f MiB (%+.1f MiB)\n",
              kSamples, static_cast<unsigned long long>(logged), static_cast<unsigned long long>(suppressed), rss0, rss1,
              rss1 - rss0);
  EXPECT_LE(logged - suppressed, std::uint64_t(3 * (kDdsLogBurst + 2)));
  dds_delete(participant);
  dds_delete(participant2);
  expectWalksARoute(*client);
  server.stop();
}

}  // namespace
}  // namespace walk::server::test
