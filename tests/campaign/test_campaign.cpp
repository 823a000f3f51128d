// walk-sim campaign's shards and merge (clients/walk_sim/campaign.hpp, issue 21): shard splitting,
// the scheduler's environment, and the merge of shard reports noticing missing, duplicated and
// conflicting indices and reports of another campaign.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "campaign.hpp"
#include "walk/model/urdf_loader.hpp"

namespace walk::sim_tool {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

TEST(CampaignShards, EveryIndexInExactlyOneShard) {
  for (int count : {1, 7, 40, 201}) {
    for (int n = 1; n <= 6; ++n) {
      std::multiset<int> seen;
      for (int k = 0; k < n; ++k)
        for (int i : shardIndices(count, Shard{k, n, "test"})) seen.insert(i);
      ASSERT_EQ(static_cast<int>(seen.size()), count);
      for (int i = 0; i < count; ++i) EXPECT_EQ(seen.count(i), 1u) << count << " runs, " << n << " shards";
    }
  }
  // Interleaved: every shard gets a share of each part of the index range.
  EXPECT_EQ(shardIndices(10, Shard{1, 4, ""}), (std::vector<int>{1, 5, 9}));
}

TEST(CampaignShards, ParsesIOverNAndRefusesNonsense) {
  const Shard s = parseShard("2/4");
  EXPECT_EQ(s.index, 2);
  EXPECT_EQ(s.count, 4);
  for (const char* bad : {"4/4", "-1/4", "1", "a/b", "1/0", "1/4x"}) {
    try {
      parseShard(bad);
      ADD_FAILURE() << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(bad), std::string::npos) << e.what();
    }
  }
}

struct EnvGuard {
  std::vector<std::string> names;
  ~EnvGuard() {
    for (const auto& n : names) unsetenv(n.c_str());
  }
  void set(const char* n, const char* v) {
    setenv(n, v, 1);
    names.push_back(n);
  }
};

TEST(CampaignShards, FromTheSchedulersEnvironment) {
  {
    EnvGuard g;
    EXPECT_FALSE(shardFromEnvironment().has_value());
    g.set("SLURM_ARRAY_TASK_ID", "3");
    g.set("SLURM_ARRAY_TASK_MIN", "1");
    g.set("SLURM_ARRAY_TASK_COUNT", "4");
    const auto s = shardFromEnvironment();
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->index, 2);  // array 1-4: task 3 is the third shard
    EXPECT_EQ(s->count, 4);
    EXPECT_EQ(s->source, "SLURM_ARRAY_TASK_ID");
  }
  {
    EnvGuard g;
    g.set("JOB_COMPLETION_INDEX", "1");
    EXPECT_THROW(shardFromEnvironment(), std::invalid_argument);  // no count
    g.set("WALK_SHARD_COUNT", "2");
    const auto s = shardFromEnvironment();
    ASSERT_TRUE(s.has_value());
    EXPECT_EQ(s->index, 1);
    EXPECT_EQ(s->count, 2);
  }
}

CampaignSpec spec(int count) {
  CampaignSpec c;
  c.name = "unit";
  c.robots = {"small"};
  c.count = count;
  c.seed = 9;
  return c;
}

json fakeRun(int i, bool passed) {
  return {{"index", i},      {"robot", "small"}, {"run_seed", 100 + i},     {"scenario", "unit_" + std::to_string(i)},
          {"features", json::array({{{"kind", "stairs"}, {"step_up_m", 0.02}}})},
          {"max_step_up_m", 0.01 * (i % 4)}, {"max_step_down_m", 0.0}, {"max_ramp_deg", 0.0},
          {"perturbations", json::object()}, {"passed", passed}, {"summary", passed ? "ok" : "fell"},
          {"rerun", "walk-sim campaign --index " + std::to_string(i)}, {"timing", {{"wall_s", 1.0 + i}}}};
}

void writeShard(const fs::path& dir, const CampaignSpec& c, int k, int n, const std::vector<json>& runs) {
  fs::create_directories(dir);
  json j = {{"campaign", c.toJson()}, {"digest", c.digest()}, {"shard", {{"index", k}, {"count", n}}}, {"runs", runs}};
  std::ofstream(dir / ("shard-" + std::to_string(k) + "-of-" + std::to_string(n) + ".json")) << j.dump();
}

fs::path tempDir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("walk_campaign_test_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

json readReport(const fs::path& dir) {
  std::ifstream in(dir / "report.json");
  json j;
  in >> j;
  return j;
}

TEST(CampaignMerge, CompleteShardsGiveThePassRateAndTheFailures) {
  const fs::path d = tempDir("complete");
  const CampaignSpec c = spec(6);
  writeShard(d / "a", c, 0, 2, {fakeRun(0, true), fakeRun(2, false), fakeRun(4, true)});
  writeShard(d / "b", c, 1, 2, {fakeRun(1, true), fakeRun(3, true), fakeRun(5, true)});
  EXPECT_EQ(mergeShards({(d / "a").string(), (d / "b").string()}, (d / "m").string()), 1);  // one failure
  const json r = readReport(d / "m");
  EXPECT_TRUE(r["complete"].get<bool>());
  EXPECT_EQ(r["pass"]["runs"], 6);
  EXPECT_EQ(r["pass"]["passed"], 5);
  ASSERT_EQ(r["failures"].size(), 1u);
  EXPECT_EQ(r["failures"][0]["index"], 2);
  EXPECT_EQ(r["failures"][0]["rerun"], "walk-sim campaign --index 2");
  EXPECT_EQ(r["per_robot_terrain"]["small"]["stairs"]["runs"], 6);
  EXPECT_TRUE(fs::exists(d / "m" / "pass_rate_step_height.png"));
  fs::remove_all(d);
}

TEST(CampaignMerge, NoticesMissingAndDuplicatedIndices) {
  const fs::path d = tempDir("missing");
  const CampaignSpec c = spec(6);
  // Shard 1 died (absent); shard 0 was re-run by the scheduler into a second folder.
  writeShard(d / "a", c, 0, 3, {fakeRun(0, true), fakeRun(3, true)});
  writeShard(d / "b", c, 0, 3, {fakeRun(0, true), fakeRun(3, true)});
  writeShard(d / "a", c, 2, 3, {fakeRun(2, true), fakeRun(5, true)});
  EXPECT_EQ(mergeShards({(d / "a").string(), (d / "b").string()}, (d / "m").string()), 2);
  const json r = readReport(d / "m");
  EXPECT_FALSE(r["complete"].get<bool>());
  EXPECT_EQ(r["missing_indices"], json::array({1, 4}));
  EXPECT_EQ(r["duplicated_indices"], json::array({0, 3}));
  EXPECT_TRUE(r["conflicting_duplicates"].empty());  // the re-run gave the same results
  EXPECT_EQ(r["pass"]["runs"], 4);
  fs::remove_all(d);
}

TEST(CampaignMerge, ADuplicateWithDifferentResultsIsAConflict) {
  const fs::path d = tempDir("conflict");
  const CampaignSpec c = spec(2);
  json other = fakeRun(1, false);
  other["timing"]["wall_s"] = 99.0;  // timing may differ; results may not
  writeShard(d / "a", c, 0, 1, {fakeRun(0, true), fakeRun(1, true)});
  writeShard(d / "b", c, 0, 1, {fakeRun(1, true)});
  EXPECT_EQ(mergeShards({(d / "a").string(), (d / "b").string()}, (d / "m").string()), 0);  // same results
  writeShard(d / "b", c, 0, 1, {other});
  EXPECT_EQ(mergeShards({(d / "a").string(), (d / "b").string()}, (d / "m").string()), 2);
  EXPECT_EQ(readReport(d / "m")["conflicting_duplicates"], json::array({"1"}));
  fs::remove_all(d);
}

TEST(CampaignMerge, RefusesReportsOfAnotherCampaign) {
  const fs::path d = tempDir("other");
  CampaignSpec c = spec(2), c2 = spec(2);
  c2.seed = 10;
  writeShard(d / "a", c, 0, 2, {fakeRun(0, true)});
  writeShard(d / "b", c2, 1, 2, {fakeRun(1, true)});
  try {
    mergeShards({(d / "a").string(), (d / "b").string()}, (d / "m").string());
    ADD_FAILURE() << "merged two campaigns";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("is of another campaign"), std::string::npos) << e.what();
  }
  EXPECT_THROW(mergeShards({(d / "none").string()}, (d / "m").string()), std::invalid_argument);
  fs::remove_all(d);
}

TEST(CampaignFile, ParsesAndNamesBadKeys) {
  const fs::path d = tempDir("file");
  const fs::path f = d / "c.yaml";
  std::ofstream(f) << "robots: [small, adult]\ncount: 10\nseed: 4\n"
                      "terrain: {kinds: [stairs, ramp], features: [1, 2], height_fraction: [0.2, 0.8]}\n"
                      "perturbations: {mass_error: 0.1, friction: [0.5, 1.0], push: {impulse_Ns: [0, 1], direction: sideways}}\n";
  const CampaignSpec c = loadCampaign(f.string());
  EXPECT_EQ(c.robots.size(), 2u);
  EXPECT_EQ(c.count, 10);
  EXPECT_EQ(c.terrain.kinds.size(), 2u);
  EXPECT_DOUBLE_EQ(c.terrain.max_height_fraction, 0.8);
  EXPECT_DOUBLE_EQ(c.perturbations.friction.min, 0.5);
  EXPECT_EQ(c.perturbations.push_direction, "sideways");
  EXPECT_NE(c.rerunCommand(3, "out").find("--index 3"), std::string::npos);
  // The same run on any index: the scenario of an index is a pure function of the campaign.
  EXPECT_EQ(campaignScenario(c, 3).yaml, campaignScenario(c, 3).yaml);
  EXPECT_NE(campaignScenario(c, 3).yaml.find("friction:"), std::string::npos);
  EXPECT_NE(campaignScenario(c, 3).yaml.find("mass_error:"), std::string::npos);
  EXPECT_NE(campaignScenario(c, 3).yaml.find("robot: adult"), std::string::npos);  // index 3 -> robots[1]
  std::ofstream(f) << "robot: small\ncount: 2\nterain: {}\n";
  try {
    loadCampaign(f.string());
    ADD_FAILURE();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'terain'"), std::string::npos) << e.what();
  }
  std::ofstream(f) << "robot: small\ncount: 2\nterrain: {kinds: [stair]}\n";
  EXPECT_THROW(loadCampaign(f.string()), std::invalid_argument);
  fs::remove_all(d);
}


TEST(CampaignFile, MotorDelayAndSensorBiasAreDrawnPerRunAndWalkTheSameTwice) {
  const fs::path d = tempDir("delay_bias");
  const fs::path f = d / "c.yaml", g = d / "without.yaml";
  const std::string common =
      "robot: small\ncount: 4\nseed: 21\nterrain: {kinds: [block], features: 1}\n"
      "perturbations: {mass_error: 0.1, friction: [0.5, 1.0], force_noise_N: 0.5";
  std::ofstream(f) << common
                   << ", motor_delay_s: [0.0, 0.010], encoder_bias_rad: 0.002, imu_tilt_bias_rad: 0.005,"
                      " gyro_bias_rad_s: 0.002, accel_bias_m_s2: 0.05, force_bias_N: 0.5, torque_bias_Nm: 0.02}\n";
  std::ofstream(g) << common << "}\n";
  const CampaignSpec c = loadCampaign(f.string()), without = loadCampaign(g.string());
  EXPECT_NE(c.digest(), without.digest());
  const Model model = loadRobot("small");
  for (int i = 0; i < 4; ++i) {
    const scenario::GeneratedScenario a = campaignScenario(c, i), b = campaignScenario(without, i);
    EXPECT_EQ(a.yaml, campaignScenario(c, i).yaml);
    const scenario::Scenario sa = scenario::parseScenario(a.yaml, "a.yaml", ".");
    const scenario::Scenario sb = scenario::parseScenario(b.yaml, "b.yaml", ".");
    // The earlier draws are untouched by the new perturbations.
    EXPECT_EQ(sa.sim.friction, sb.sim.friction);
    EXPECT_EQ(sa.mass_error.fraction, sb.mass_error.fraction);
    EXPECT_EQ(sa.sim.sensor_seed, sb.sim.sensor_seed);
    // The delay: whole milliseconds in [0, 10 ms]; every bias within its drawn magnitude.
    EXPECT_GE(sa.sim.motor_delay_s, 0.0);
    EXPECT_LE(sa.sim.motor_delay_s, 0.010 + 1e-12);
    EXPECT_NEAR(sa.sim.motor_delay_s * 1000.0, std::round(sa.sim.motor_delay_s * 1000.0), 1e-9);
    EXPECT_EQ(sb.sim.motor_delay_s, 0.0);
    ASSERT_EQ(sa.sim.encoder_bias_rad.size(), model.nq()) << a.yaml;
    EXPECT_LE(sa.sim.encoder_bias_rad.cwiseAbs().maxCoeff(), 0.002);
    EXPECT_GT(sa.sim.encoder_bias_rad.cwiseAbs().maxCoeff(), 0.0);
    EXPECT_EQ(sb.sim.encoder_bias_rad.size(), 0);
    EXPECT_LE(sa.sim.imu_tilt_bias_rad.cwiseAbs().maxCoeff(), 0.005);
    EXPECT_GT(sa.sim.imu_tilt_bias_rad.norm(), 0.0);
    EXPECT_LE(sa.sim.force_bias_N[1].cwiseAbs().maxCoeff(), 0.5);
    EXPECT_GT(sa.sim.force_bias_N[0].norm(), 0.0);
    EXPECT_LE(sa.sim.torque_bias_Nm[0].cwiseAbs().maxCoeff(), 0.02);
  }
  // A scenario's delay must be whole physics steps; a bias list of the wrong length is refused
  // when the robot is built.
  {
    std::string y = campaignScenario(c, 0).yaml;
    const auto k = y.find("motor_delay_s: ");
    ASSERT_NE(k, std::string::npos);
    y.replace(k, y.find(',', k) - k, "motor_delay_s: 0.0025");
    try {
      scenario::parseScenario(y, "d.yaml", ".");
      ADD_FAILURE() << "a delay of 2.5 physics steps accepted";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find("motor_delay_s"), std::string::npos) << e.what();
    }
  }
  // The same index walks to the same result (a pure function of campaign and index).
  const json r1 = runCampaignIndex(c, 1, (d / "out").string());
  const json r2 = runCampaignIndex(c, 1, (d / "out").string());
  EXPECT_EQ(deterministicPart(r1), deterministicPart(r2));
  EXPECT_FALSE(r1["rejected"].get<bool>()) << r1.dump();
  EXPECT_TRUE(r1["perturbations"].contains("motor_delay_s"));
  EXPECT_TRUE(r1["perturbations"].contains("encoder_bias_rad"));
  std::ofstream(f) << "robot: small\ncount: 2\nperturbations: {motor_delay_s: [0, 0.5]}\n";
  try {
    loadCampaign(f.string());
    ADD_FAILURE() << "a 0.5 s motor delay accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("motor_delay_s"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

TEST(CampaignMerge, LargestPushSurvivedPerRobotAndDirection) {
  const fs::path d = tempDir("push");
  CampaignSpec c = spec(5);
  c.perturbations.push_impulse_Ns = Range{0.0, 1.0, true};
  auto pushed = [](int i, double J, double dir_deg, bool fell) {
    json r = fakeRun(i, !fell);
    r["rejected"] = false;
    r["fell"] = fell;
    r["perturbations"] = {{"push_impulse_Ns", J}, {"push_time_fraction", 0.5}, {"push_direction_deg", dir_deg}};
    return r;
  };
  writeShard(d / "a", c, 0, 1,
             {pushed(0, 0.2, 10.0, false), pushed(1, 0.3, -30.0, false), pushed(2, 0.25, 20.0, true),
              pushed(3, 0.4, 170.0, false), pushed(4, 0.1, 90.0, true)});
  mergeShards({(d / "a").string()}, (d / "m").string());
  const json r = readReport(d / "m");
  const json& p = r["push"]["small"];
  EXPECT_DOUBLE_EQ(p["forward"]["largest_survived_Ns"].get<double>(), 0.3);
  EXPECT_EQ(p["forward"]["largest_survived_index"], 1);
  EXPECT_DOUBLE_EQ(p["forward"]["smallest_fallen_Ns"].get<double>(), 0.25);
  EXPECT_EQ(p["forward"]["runs"], 3);
  EXPECT_DOUBLE_EQ(p["backward"]["largest_survived_Ns"].get<double>(), 0.4);
  EXPECT_FALSE(p["sideways"].contains("largest_survived_Ns"));
  EXPECT_EQ(p["sideways"]["fell"], 1);
  EXPECT_TRUE(fs::exists(d / "m" / "push_recovery.png"));
  fs::remove_all(d);
}

}  // namespace
}  // namespace walk::sim_tool
