// COG-height mode `optimised` (footstep_plan.hpp): parsed as a request by the gait, resolved from
// the database by cog_opt::resolveOptimisedHeight, refused unresolved by the GaitGenerator, and
// accepted in scenario YAML.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <unistd.h>
#include <string>

#include "cog_opt_test_helpers.hpp"
#include "walk/cog_opt/cz_database.hpp"
#include "walk/cog_opt/cz_pipeline.hpp"
#include "walk/cog_opt/knee_reach.hpp"
#include "walk/cog_opt/optimised_plan.hpp"
#include "walk/gait/gait_generator.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/gait/support_schedule.hpp"
#include "walk/scenario/scenario.hpp"

namespace walk::cog_opt {
namespace {

const std::string kTable51Optimised = R"(
robot: adult
defaults: {step_time_s: 2.0, dsp_time_s: 0.4, swing_height_m: 0.03, initial_dsp_s: 2.0, final_dsp_s: 1.0}
cog_height: {mode: optimised}
initial:
  left:  {x: 0.0, y: 0.09, z: 0.0, yaw: 0.0}
  right: {x: 0.0, y: -0.09, z: 0.0, yaw: 0.0}
steps:
  - {side: right, x: 0.1, y: -0.09, z: 0.0, yaw: 0.0}
  - {side: left,  x: 0.2, y: 0.09,  z: 0.0, yaw: 0.0}
)";

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

TEST(OptimisedMode, ParsesAsARequestWithAnOptionalDatabase) {
  const gait::FootstepPlan p = gait::parseFootstepPlan(kTable51Optimised, "/some/dir");
  EXPECT_EQ(p.cog_height.mode, gait::CogHeightMode::optimised);
  EXPECT_TRUE(p.cog_height.database.empty());
  EXPECT_STREQ(gait::cogHeightModeName(p.cog_height.mode), "optimised");

  std::string text = kTable51Optimised;
  text.replace(text.find("{mode: optimised}"), 17, "{mode: optimised, database: db/cz.json}");
  EXPECT_EQ(gait::parseFootstepPlan(text, "/some/dir").cog_height.database, "/some/dir/db/cz.json");

  text = kTable51Optimised;
  text.replace(text.find("{mode: optimised}"), 17, "{mode: optimised, height_m: 0.7}");
  EXPECT_NE(errorOf([&] { gait::parseFootstepPlan(text); }).find("height_m"), std::string::npos);
  text = kTable51Optimised;
  text.replace(text.find("{mode: optimised}"), 17, "{mode: optimized}");
  EXPECT_NE(errorOf([&] { gait::parseFootstepPlan(text); }).find("profile or optimised"), std::string::npos);
}

TEST(OptimisedMode, TheGaitRefusesAnUnresolvedRequest) {
  const gait::FootstepPlan p = gait::parseFootstepPlan(kTable51Optimised);
  const gait::GaitLimits limits = gait::gaitLimitsFromModel(test::adultRobot());
  const std::string e = errorOf([&] { gait::GaitGenerator(limits).generate(p); });
  EXPECT_NE(e.find("mode 'optimised'"), std::string::npos) << e;
  EXPECT_NE(e.find("resolveOptimisedHeight"), std::string::npos) << e;
}

// Table 5-1's walk in mode optimised: a profile plan from the shipped database, the same as
// optimisedHeightPlan with that database, and one the gait generator accepts with the reach
// check of the optimiser's knee margin (kneeMarginLimitFactors, docs/COG_HEIGHT_OPT.md).
TEST(OptimisedMode, ResolvesFromTheShippedDatabaseToAWalkableProfile) {
  const gait::FootstepPlan request = gait::parseFootstepPlan(kTable51Optimised);
  const gait::GaitLimits limits = gait::gaitLimitsFromModel(test::adultRobot());
  const gait::FootstepPlan out = resolveOptimisedHeight(request, limits);
  ASSERT_EQ(out.cog_height.mode, gait::CogHeightMode::profile);
  const CzDatabase db = loadCzDatabase(defaultCzDatabasePath());
  const gait::FootstepPlan direct = optimisedHeightPlan(request, limits, CzLookup(db.robot("adult")));
  ASSERT_EQ(out.cog_height.profile.size(), direct.cog_height.profile.size());
  for (std::size_t k = 0; k < out.cog_height.profile.size(); ++k) {
    EXPECT_DOUBLE_EQ(out.cog_height.profile[k].first, direct.cog_height.profile[k].first);
    EXPECT_DOUBLE_EQ(out.cog_height.profile[k].second, direct.cog_height.profile[k].second);
  }
  EXPECT_DOUBLE_EQ(out.cog_height.profile.back().first, gait::SupportSchedule(request).duration());
  const gait::GaitLimits reach =
      gait::gaitLimitsFromModel(test::adultRobot(), kneeMarginLimitFactors(test::adultRobot(), CzPipelineOptions{}.knee_margin_rad));
  EXPECT_NO_THROW(gait::GaitGenerator(reach).generate(out));
  // Other modes pass through unchanged.
  const gait::FootstepPlan constant = resolveOptimisedHeight(test::table51Plan(), limits);
  EXPECT_EQ(constant.cog_height.mode, gait::CogHeightMode::constant);
  EXPECT_DOUBLE_EQ(constant.cog_height.height_m, test::table51Plan().cog_height.height_m);
}

// The database is read once per path and shared: a second resolve (as every re-plan of a session
// does) uses the loaded copy, even with the file gone from the disk.
TEST(OptimisedMode, TheDatabaseIsLoadedOnceAndShared) {
  const auto dir = std::filesystem::temp_directory_path() / ("walk_cz_shared_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "cz_database.json").string();
  std::filesystem::copy_file(defaultCzDatabasePath(), path, std::filesystem::copy_options::overwrite_existing);
  gait::FootstepPlan request = gait::parseFootstepPlan(kTable51Optimised);
  request.cog_height.database = path;
  const gait::GaitLimits limits = gait::gaitLimitsFromModel(test::adultRobot());
  const gait::FootstepPlan first = resolveOptimisedHeight(request, limits);
  const std::shared_ptr<const CzDatabase> shared = sharedCzDatabase(path);
  std::filesystem::remove_all(dir);
  EXPECT_EQ(sharedCzDatabase(path).get(), shared.get());  // the same loaded copy
  const gait::FootstepPlan again = resolveOptimisedHeight(request, limits);
  ASSERT_EQ(again.cog_height.profile.size(), first.cog_height.profile.size());
  for (std::size_t k = 0; k < first.cog_height.profile.size(); ++k)
    EXPECT_EQ(again.cog_height.profile[k], first.cog_height.profile[k]);
  // A path that was never loaded is still read from disk, and its absence named.
  EXPECT_NE(errorOf([&] { sharedCzDatabase((dir / "other.json").string()); }).find("does not exist"),
            std::string::npos);
}

TEST(OptimisedMode, APlanOutsideTheGridIsRejectedNamingTheStepAndParameter) {
  gait::FootstepPlan p = gait::parseFootstepPlan(kTable51Optimised);
  const gait::GaitLimits limits = gait::gaitLimitsFromModel(test::adultRobot());
  p.steps[1].step_time_s = 3.0;
  try {
    resolveOptimisedHeight(p, limits);
    ADD_FAILURE() << "no error";
  } catch (const gait::PlanError& e) {
    const std::string w = e.what();
    EXPECT_EQ(e.step, 1);
    EXPECT_NE(w.find("cog_height mode 'optimised': step 1: cz database 'adult': step_time_s = 3 is outside the grid [1.5, 2.5]"),
              std::string::npos)
        << w;
  }
  p = gait::parseFootstepPlan(kTable51Optimised);
  p.steps[0].placement.x_m = 0.3;  // a 0.3 m step
  const std::string e = errorOf([&] { resolveOptimisedHeight(p, limits); });
  EXPECT_NE(e.find("step 0: cz database 'adult': step_length_m = 0.3 is outside the grid [0.05, 0.15]"), std::string::npos) << e;
}

TEST(OptimisedMode, AMissingDatabaseOrRobotIsNamed) {
  gait::FootstepPlan p = gait::parseFootstepPlan(kTable51Optimised);
  const gait::GaitLimits limits = gait::gaitLimitsFromModel(test::adultRobot());
  p.cog_height.database = "/nonexistent/cz_database.json";
  std::string e = errorOf([&] { resolveOptimisedHeight(p, limits); });
  EXPECT_NE(e.find("'/nonexistent/cz_database.json' does not exist"), std::string::npos) << e;
  EXPECT_NE(e.find("walk-plan cz-database"), std::string::npos) << e;
  p = gait::parseFootstepPlan(kTable51Optimised);
  p.robot = "giant";
  e = errorOf([&] { resolveOptimisedHeight(p, limits); });
  EXPECT_NE(e.find("no robot 'giant'"), std::string::npos) << e;
}

TEST(OptimisedMode, ScenarioYamlAcceptsTheMode) {
  const std::string text = R"(
robot: adult
plan_file: plans/adult_table_5_1.yaml
cog_height: {mode: optimised, database: cz_database/cz_database.json}
)";
  const std::string dir = std::string(WALK_SOURCE_DIR) + "/scenarios";
  const scenario::Scenario s = scenario::parseScenario(text, "<inline>", dir);
  ASSERT_TRUE(s.plan);
  EXPECT_EQ(s.plan->cog_height.mode, gait::CogHeightMode::optimised);
  EXPECT_EQ(s.plan->cog_height.database, dir + "/cz_database/cz_database.json");
  const std::string bad = R"(
robot: adult
plan_file: plans/adult_table_5_1.yaml
cog_height: {mode: optimised, height_m: 0.7}
)";
  const std::string e = errorOf([&] { scenario::parseScenario(bad, "<inline>", dir); });
  EXPECT_NE(e.find("height_m"), std::string::npos) << e;
}

}  // namespace
}  // namespace walk::cog_opt
