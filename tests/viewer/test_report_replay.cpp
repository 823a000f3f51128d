// A walk-sim report's run as a walk-viewer recording (docs/VIEWER.md, "Replay of a scenario
// report"): the lines the page replays, and the refusals naming what is missing.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "walk/viewer/bridge.hpp"
#include "walk/viewer/report_replay.hpp"

namespace walk::viewer {
namespace {

using nlohmann::json;
using ::testing::HasSubstr;

json pose(double x, double y, double z) { return {{"p", {x, y, z}}, {"q", {0.0, 0.0, 0.0, 1.0}}}; }

json report(const RobotView& view, int frames) {
  json fr = json::array();
  const std::vector<double> q(view.joints.size(), 0.1);
  for (int i = 0; i < frames; ++i) {
    const double x = 0.01 * i;
    fr.push_back({{"t", 0.05 * i}, {"mode", 1}, {"phase", i % 2}, {"stance", 0}, {"step", i / 4}, {"steps", 2},
                  {"pelvis", pose(x, 0.0, 0.3)}, {"soles", {pose(x, 0.05, 0.0), pose(x, -0.05, 0.0)}}, {"q", q},
                  {"q_dot", q}, {"q_cmd", q}, {"cog_planned", {x, 0, 0.25}}, {"cog", {x, 0, 0.25}},
                  {"zmp_ref", {x, 0, 0}}, {"zmp_model", {x, 0, 0}}, {"zmp", {x, 0, 0}}, {"zmp_valid", true}});
  }
  json trajectory = {{"hz", 20.0},
                     {"joints", view.joints},
                     {"frames", fr},
                     {"footsteps",
                      {{{"index", 0}, {"side", "right"}, {"sole", pose(0.1, -0.05, 0)}, {"lift_off", 0.5}, {"touch_down", 0.9}, {"transfer_end", 1.0}},
                       {{"index", 1}, {"side", "left"}, {"sole", pose(0.1, 0.05, 0)}, {"lift_off", 1.0}, {"touch_down", 1.4}, {"transfer_end", 1.5}}}},
                     {"terrain",
                      {{"ground_z", 0.0},
                       {"objects",
                        {{{"id", "tread"}, {"kind", "box"}, {"center", {0.3, 0.0}}, {"yaw", 0.0}, {"half", {0.1, 0.2}},
                          {"bottom", 0.0}, {"top", 0.03}, {"slope", 0.0}}}}}}};
  return {{"passed", false},
          {"runs",
           {{{"scenario", "no_trajectory"}, {"robot", "small"}, {"passed", true}, {"summary", "ok"}},
            {{"scenario", "stairs"}, {"robot", "small"}, {"source", "/x/stairs.yaml"}, {"passed", false},
             {"summary", "fell"}, {"outcome", {{"fell", true}}}, {"trajectory", trajectory}}}}};
}

TEST(ReportReplay, ARunsTrajectoryBecomesTheRecordingThePageReplays) {
  const RobotView view = robotView("small");
  const json r = report(view, 12);
  EXPECT_TRUE(isScenarioReport(r.dump()));
  EXPECT_FALSE(isScenarioReport("{\"type\":\"recording\"}\n{\"type\":\"state\"}\n"));
  const auto lines = reportRecording(r, "report.json", "", "");  // the first run with a trajectory
  ASSERT_EQ(lines.size(), 4u + 12u + 1u);
  const json header = json::parse(lines[0]);
  EXPECT_EQ(header["type"], "recording");
  EXPECT_EQ(header["urdf_path"], view.urdf_path);
  EXPECT_EQ(header["report"]["run"], "stairs");
  EXPECT_EQ(header["report"]["passed"], false);
  EXPECT_EQ(json::parse(lines[1])["type"], "scenario");
  const json terrain = json::parse(lines[2]);
  ASSERT_EQ(terrain["objects"].size(), 1u);
  EXPECT_DOUBLE_EQ(terrain["objects"][0]["top"].get<double>(), 0.03);
  const json plan = json::parse(lines[3]);
  ASSERT_EQ(plan["footsteps"].size(), 2u);
  EXPECT_EQ(plan["footsteps"][0]["side"], "right");
  EXPECT_DOUBLE_EQ(plan["footsteps"][1]["touch_down"].get<double>(), 1.4);
  for (int i = 0; i < 12; ++i) {
    const json s = json::parse(lines[4 + static_cast<std::size_t>(i)]);
    ASSERT_EQ(s["type"], "state");
    EXPECT_NEAR(s["pelvis"]["p"][0].get<double>(), 0.01 * i, 1e-9);
    EXPECT_EQ(s["q_cmd"].size(), view.joints.size());
    EXPECT_FALSE(s["support"].empty());  // the support polygon from the soles
  }
  const json verdict = json::parse(lines.back());
  EXPECT_EQ(verdict["type"], "walking");
  EXPECT_EQ(verdict["status"], "fell");
  EXPECT_THAT(verdict["detail"].get<std::string>(), HasSubstr("fell"));
}

TEST(ReportReplay, RefusalsNameWhatIsMissing) {
  const RobotView view = robotView("small");
  const json r = report(view, 3);
  try {
    reportRecording(r, "report.json", "no_trajectory", "");
    FAIL() << "a run without a trajectory was replayed";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("run 'no_trajectory' has no trajectory"));
    EXPECT_THAT(e.what(), HasSubstr("--trajectory-hz 20"));
  }
  try {
    reportRecording(r, "report.json", "nope", "");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("no run 'nope' in report.json (runs: no_trajectory, stairs)"));
  }
  try {
    reportRecording(r, "report.json", "stairs", "adult");  // another robot's joints
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("are not those of the robot 'adult'"));
  }
  json broken = r;
  broken["runs"][1]["trajectory"]["frames"][1]["q"] = json::array({1.0});
  try {
    reportRecording(broken, "report.json", "stairs", "");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("run 'stairs' frame 1: 'q' is not an array of"));
  }
}

}  // namespace
}  // namespace walk::viewer
