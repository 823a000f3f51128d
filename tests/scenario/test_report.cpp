// The scenario report (report.hpp): the fields every runner writes, a failed run, the suite file.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "walk/scenario/report.hpp"

namespace walk::scenario {
namespace {

TEST(ScenarioReport, HasTheFieldsOfEveryRunner) {
  Scenario s;
  s.name = "walk_a";
  s.source = "/x/walk_a.yaml";
  s.description = "a short walk";
  s.robot = "small";
  s.expect.max_mean_zmp_error_m = 0.01;
  RunOutcome o;
  o.completed = true;
  o.goal = {0.5, 0.1, 0.25};
  o.final_feet_middle = {0.47, 0.14};
  o.final_heading_rad = 0.2;
  o.zmp_error.add({0, 0, 0}, {0.02, 0, 0});
  o.zmp_error.add({0, 0, 0}, {0.0, 0.04, 0});
  o.sim_time_s = 6.0;
  const Verdict v = checkExpectations(s.expect, o);
  const nlohmann::json j = scenarioReport("walk_a", s, v, o, 2.0);
  EXPECT_EQ(j["scenario"], "walk_a");
  EXPECT_EQ(j["source"], "/x/walk_a.yaml");
  EXPECT_EQ(j["description"], "a short walk");
  EXPECT_EQ(j["robot"], "small");
  EXPECT_FALSE(j["passed"].get<bool>());  // mean ZMP error 0.03 m > 0.01 m
  EXPECT_EQ(j["summary"], v.summary());
  ASSERT_EQ(j["checks"].size(), v.results.size());
  EXPECT_EQ(j["checks"][0]["name"], v.results[0].name);
  const nlohmann::json& out = j["outcome"];
  EXPECT_TRUE(out["completed"].get<bool>());
  EXPECT_EQ(out["goal"], nlohmann::json({0.5, 0.1, 0.25}));
  EXPECT_NEAR(out["goal_distance_m"].get<double>(), 0.05, 1e-12);  // (0.03, 0.04)
  EXPECT_NEAR(out["mean_zmp_error_m"].get<double>(), 0.03, 1e-12);
  EXPECT_NEAR(out["max_zmp_error_m"].get<double>(), 0.04, 1e-12);
  EXPECT_EQ(out["zmp_samples"], 2);
  EXPECT_DOUBLE_EQ(j["timing"]["sim_time_s"].get<double>(), 6.0);
  EXPECT_DOUBLE_EQ(j["timing"]["wall_time_s"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["timing"]["real_time_factor"].get<double>(), 3.0);
}

TEST(ScenarioReport, SuiteFilePassesOnlyWhenEveryRunPasses) {
  const auto dir = std::filesystem::temp_directory_path() / ("walk_report_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "report.json").string();
  const nlohmann::json ok = {{"scenario", "a"}, {"passed", true}};
  const nlohmann::json bad = failedRunReport("b", "/x/b.yaml", "adult", "robot 'x' unknown");
  EXPECT_EQ(bad["summary"], "robot 'x' unknown");
  EXPECT_EQ(bad["error"], "robot 'x' unknown");
  EXPECT_FALSE(bad["passed"].get<bool>());
  writeSuiteReport(path, {ok});
  EXPECT_TRUE(nlohmann::json::parse(std::ifstream(path))["passed"].get<bool>());
  writeSuiteReport(path, {ok, bad});
  const nlohmann::json r = nlohmann::json::parse(std::ifstream(path));
  EXPECT_FALSE(r["passed"].get<bool>());
  ASSERT_EQ(r["runs"].size(), 2u);
  EXPECT_EQ(r["runs"][1]["scenario"], "b");
  std::filesystem::remove_all(dir);
  try {
    writeSuiteReport((dir / "missing" / "report.json").string(), {ok});
    ADD_FAILURE() << "no error for an unwritable path";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("missing/report.json"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace walk::scenario
