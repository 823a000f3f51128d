// The server survives hostile input: >= 100,000 random requests (valid and invalid) and samples
// that are not requests at all (a foreign type published under a request topic's name and type
// name), and still answers afterwards.
#include <gtest/gtest.h>

#include <dds/dds.h>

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

TEST(ServerRobustness, SurvivesOneHundredThousandRandomRequests) {
  const ServerOptions options = testServerOptions("fuzz");
  Server server(options);
  server.start();
  auto client = connect(options, "fuzzer");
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
  const ServerOptions options = testServerOptions("junk");
  Server server(options);
  server.start();
  auto client = connect(options, "honest");

  const dds_entity_t participant = dds_create_participant(options.domain_id, nullptr, nullptr);
  ASSERT_GT(participant, 0);
  const dds_topic_descriptor_t junk_fs = impostor(walktest_Junk__desc, "walk::msg::dds_::FootstepDataList_");
  const dds_topic_descriptor_t junk_cmd = impostor(walktest_JunkString__desc, "walk::msg::dds_::Command_");
  dds_qos_t* qos = topics::requestQos();
  const dds_entity_t t_fs = dds_create_topic(participant, &junk_fs,
                                             topics::name(options.robot, topics::kFootstepRequest).c_str(), nullptr, nullptr);
  const dds_entity_t t_cmd = dds_create_topic(participant, &junk_cmd,
                                              topics::name(options.robot, topics::kCommandRequest).c_str(), nullptr, nullptr);
  ASSERT_GT(t_fs, 0) << dds_strretcode(t_fs);
  ASSERT_GT(t_cmd, 0) << dds_strretcode(t_cmd);
  // A foreign type under a request topic's name but its own type name.
  const dds_entity_t t_other = dds_create_topic(participant, &walktest_Junk__desc,
                                                topics::name(options.robot, topics::kRouteRequest).c_str(), nullptr, nullptr);
  ASSERT_GT(t_other, 0) << dds_strretcode(t_other);
  const dds_entity_t w_fs = dds_create_writer(participant, t_fs, qos, nullptr);
  const dds_entity_t w_cmd = dds_create_writer(participant, t_cmd, qos, nullptr);
  const dds_entity_t w_other = dds_create_writer(participant, t_other, qos, nullptr);
  dds_delete_qos(qos);
  ASSERT_GT(w_fs, 0);
  ASSERT_GT(w_cmd, 0);
  ASSERT_GT(w_other, 0);

  std::mt19937 rng(7);
  std::uniform_int_distribution<int> byte(0, 255), length(0, 400);
  std::vector<unsigned char> bytes;
  std::string text;
  for (int i = 0; i < 2000; ++i) {
    bytes.resize(static_cast<std::size_t>(length(rng)));
    for (auto& b : bytes) b = static_cast<unsigned char>(byte(rng));
    walktest_Junk_ junk{};
    junk.bytes._length = junk.bytes._maximum = static_cast<uint32_t>(bytes.size());
    junk.bytes._buffer = bytes.data();
    junk.bytes._release = false;
    EXPECT_GE(dds_write(w_fs, &junk), 0);
    EXPECT_GE(dds_write(w_other, &junk), 0);
    text.assign(static_cast<std::size_t>(length(rng) % 80), 'x');
    for (auto& c : text) c = static_cast<char>(1 + byte(rng) % 126);
    walktest_JunkString_ js{const_cast<char*>(text.c_str()), static_cast<unsigned long long>(rng())};
    EXPECT_GE(dds_write(w_cmd, &js), 0);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  // The server still runs and answers.
  auto ping = client->request(commandRequest(command::kPing), 5.0);
  ASSERT_TRUE(ping);
  EXPECT_TRUE(ping->accepted);
  const auto before = server.cycles();
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_GT(server.cycles(), before);
  // Whatever of the junk decoded as a request was rejected with a reason, never accepted.
  EXPECT_EQ(server.counters().accepted.load(), 1u);  // the ping
  dds_delete(participant);
  server.stop();
}

}  // namespace
}  // namespace walk::server::test
