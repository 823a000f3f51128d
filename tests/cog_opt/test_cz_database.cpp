// The optimised-COG-height database: the lookup returns stored profiles at grid points,
// interpolates between them, rejects out-of-grid queries by name, does not allocate; the stored
// file parses; a plan is turned into a profile-mode plan; a small grid builds end to end.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "allocation_counter.hpp"
#include "cog_opt_test_helpers.hpp"
#include "walk/cog_opt/cz_database.hpp"
#include "walk/cog_opt/cz_database_build.hpp"
#include "walk/cog_opt/optimised_plan.hpp"
#include "walk/gait/support_schedule.hpp"

namespace walk::cog_opt {
namespace {

// A synthetic robot table whose knot values are an affine function of the parameters (so
// multilinear interpolation reproduces it exactly) plus a knot-dependent offset.
CzDatabase syntheticDatabase() {
  CzDatabase db;
  CzDatabase::Robot r;
  r.name = "test";
  r.axes = {{{0.05, 0.10, 0.15}, {0.02, 0.04}, {1.5, 2.0, 2.5}}};
  for (int k = 0; k < 5; ++k) r.knots.push_back({k, k == 0 ? 0.0 : 1.0});
  r.entries.resize(18);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 3; ++k) {
        CzDatabaseEntry& e = r.entries[r.entryIndex(i, j, k)];
        for (int n = 0; n < 5; ++n)
          e.cz_m.push_back(0.7 + 0.01 * n + 0.1 * r.axes[0][i] - 0.2 * r.axes[1][j] + 0.003 * r.axes[2][k] + 1e-4 * i * k);
      }
  db.robots.push_back(r);
  return db;
}

double expected(const CzQuery& q, int n) {
  // The bilinear i*k term: i and k are the cell coordinates, linear inside a cell.
  const double fi = (q.step_length_m - 0.05) / 0.05, fk = (q.step_time_s - 1.5) / 0.5;
  return 0.7 + 0.01 * n + 0.1 * q.step_length_m - 0.2 * q.step_height_m + 0.003 * q.step_time_s + 1e-4 * fi * fk;
}

TEST(CzDatabase, LookupAtAGridPointReturnsTheStoredProfile) {
  const CzDatabase db = syntheticDatabase();
  const CzLookup lookup(db.robot("test"));
  std::vector<double> out(5);
  const CzDatabase::Robot& r = db.robots[0];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 2; ++j)
      for (int k = 0; k < 3; ++k) {
        lookup.lookup({r.axes[0][i], r.axes[1][j], r.axes[2][k]}, out);
        for (int n = 0; n < 5; ++n) EXPECT_DOUBLE_EQ(out[n], r.entries[r.entryIndex(i, j, k)].cz_m[n]) << i << j << k << n;
      }
}

TEST(CzDatabase, LookupBetweenGridPointsInterpolatesMultilinearly) {
  const CzDatabase db = syntheticDatabase();
  const CzLookup lookup(db.robot("test"));
  std::vector<double> out(5);
  for (const CzQuery& q : {CzQuery{0.075, 0.03, 1.75}, CzQuery{0.12, 0.021, 2.4}, CzQuery{0.15, 0.04, 2.2}, CzQuery{0.051, 0.039, 1.5}}) {
    lookup.lookup(q, out);
    for (int n = 0; n < 5; ++n) EXPECT_NEAR(out[n], expected(q, n), 1e-12) << q.step_length_m << " " << q.step_time_s;
  }
  // Halfway along one axis: the mean of the two stored profiles.
  const CzDatabase::Robot& r = db.robots[0];
  lookup.lookup({0.075, 0.02, 1.5}, out);
  for (int n = 0; n < 5; ++n)
    EXPECT_NEAR(out[n], 0.5 * (r.entries[r.entryIndex(0, 0, 0)].cz_m[n] + r.entries[r.entryIndex(1, 0, 0)].cz_m[n]), 1e-12);
}

TEST(CzDatabase, OutOfGridQueriesNameTheParameterAndTheRange) {
  const CzDatabase db = syntheticDatabase();
  const CzLookup lookup(db.robot("test"));
  std::vector<double> out(5);
  auto message = [&](const CzQuery& q) {
    try {
      lookup.lookup(q, out);
    } catch (const std::out_of_range& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message({0.3, 0.03, 2.0}), "cz database 'test': step_length_m = 0.3 is outside the grid [0.05, 0.15]");
  EXPECT_EQ(message({0.1, 0.01, 2.0}), "cz database 'test': step_height_m = 0.01 is outside the grid [0.02, 0.04]");
  EXPECT_EQ(message({0.1, 0.03, 3.0}), "cz database 'test': step_time_s = 3 is outside the grid [1.5, 2.5]");
  EXPECT_NE(message({0.1, 0.03, std::nan("")}).find("step_time_s"), std::string::npos);
  EXPECT_THROW(db.robot("tall"), std::invalid_argument);
}

TEST(CzDatabase, LookupDoesNotAllocate) {
  const CzDatabase db = syntheticDatabase();
  const CzLookup lookup(db.robot("test"));
  std::vector<double> out(5);
  EXPECT_EQ(test::allocationsDuring([&] { lookup.lookup({0.08, 0.03, 2.2}, out); }), 0);
}

TEST(CzDatabase, JsonRoundTripAndErrorsNameTheField) {
  const CzDatabase db = syntheticDatabase();
  const CzDatabase back = parseCzDatabase(toJson(db));
  ASSERT_EQ(back.robots.size(), 1u);
  EXPECT_EQ(back.robots[0].axes, db.robots[0].axes);
  ASSERT_EQ(back.robots[0].entries.size(), 18u);
  for (std::size_t e = 0; e < 18; ++e)
    for (int n = 0; n < 5; ++n) EXPECT_NEAR(back.robots[0].entries[e].cz_m[n], db.robots[0].entries[e].cz_m[n], 1e-6);
  auto error = [](const std::string& text) {
    try {
      parseCzDatabase(text);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error("{}").find("missing field 'robots'"), std::string::npos);
  EXPECT_NE(error("{\"robots\": [{\"name\": \"x\"}]}").find("robot 'x': missing field 'dsp_fraction'"), std::string::npos);
  EXPECT_NE(error("not json").find("not valid JSON"), std::string::npos);
}

// The database in the repository (built by `walk-plan cz-database`) parses, covers both robots,
// and its adult entry at Table 5-1's walk is cheaper than the best constant.
TEST(CzDatabase, StoredDatabaseCoversBothRobots) {
  const CzDatabase db = loadCzDatabase(std::string(WALK_SOURCE_DIR) + "/scenarios/cz_database/cz_database.json");
  for (const char* name : {"small", "adult"}) {
    const CzDatabase::Robot& r = db.robot(name);
    for (const CzDatabaseEntry& e : r.entries) EXPECT_LT(e.optimised_cost, e.best_constant_cost) << name;
  }
  const CzLookup lookup(db.robot("adult"));
  std::vector<double> cz(static_cast<std::size_t>(lookup.knots()));
  lookup.lookup({0.1, 0.03, 2.0}, cz);
  for (double c : cz) EXPECT_TRUE(c > 0.6 && c < 0.77) << c;
}

// A plan asking for optimised height -> a profile-mode plan whose knots sit at the canonical
// fractions of the plan's own phases.
TEST(CzDatabase, PlanBecomesAProfilePlanThroughTheDatabase) {
  const CzDatabase db = loadCzDatabase(std::string(WALK_SOURCE_DIR) + "/scenarios/cz_database/cz_database.json");
  const Model& model = test::adultRobot();
  const gait::GaitLimits limits = gait::gaitLimitsFromModel(model);
  const CzLookup lookup(db.robot("adult"));
  gait::FootstepPlan plan = test::table51Plan();
  // Four steps of 0.12 m, 1.8 s.
  plan.defaults.step_time_s = 1.8;
  plan.defaults.dsp_time_s = 0.36;
  plan.steps.clear();
  for (int i = 0; i < 4; ++i) {
    gait::FootstepPlanStep s;
    s.side = i % 2 == 0 ? Side::Right : Side::Left;
    s.placement = {0.12 * (i + 1), i % 2 == 0 ? -0.09 : 0.09, 0.0, 0.0};
    plan.steps.push_back(s);
  }
  const std::vector<CzQuery> q = stepQueries(plan, limits);
  ASSERT_EQ(q.size(), 4u);
  EXPECT_NEAR(q[0].step_length_m, 0.12, 1e-12);
  EXPECT_NEAR(q[3].step_time_s, 1.8, 1e-12);
  const gait::FootstepPlan out = optimisedHeightPlan(plan, limits, lookup);
  EXPECT_EQ(out.cog_height.mode, gait::CogHeightMode::profile);
  const gait::SupportSchedule schedule(plan);
  // Standing 2 knots + 4 steps x (4 SSP + 2 DSP) + settling 2, plus t = 0.
  EXPECT_EQ(out.cog_height.profile.size(), 1u + 2u + 4u * 6u + 2u);
  EXPECT_DOUBLE_EQ(out.cog_height.profile.back().first, schedule.duration());
  // The first step's SSP knots are the database's first-step SSP knots at (0.12, 0.03, 1.8).
  std::vector<double> cz(static_cast<std::size_t>(lookup.knots()));
  lookup.lookup(q[0], cz);
  EXPECT_DOUBLE_EQ(out.cog_height.profile[3].second, cz[3]);
  // A step outside the grid is named.
  plan.steps[2].step_time_s = 3.0;
  try {
    optimisedHeightPlan(plan, limits, lookup);
    ADD_FAILURE() << "no error";
  } catch (const std::out_of_range& e) {
    EXPECT_NE(std::string(e.what()).find("step 2: cz database 'adult': step_time_s = 3"), std::string::npos) << e.what();
  }
}

// The build on a one-point grid of the small robot: the knot layout is the canonical walk's and
// the optimised profile is cheaper than the best constant.
TEST(CzDatabase, BuildsAOnePointGrid) {
  const Model& model = test::smallRobot();
  const CzDatabase::Robot r = buildCzDatabaseRobot(model, "small", {{{0.03}, {0.015}, {0.8}}});
  ASSERT_EQ(r.entries.size(), 1u);
  EXPECT_EQ(r.knots.size(), 17u);
  EXPECT_EQ(r.knots.front().interval, 0);
  EXPECT_EQ(r.knots.back().interval, 5);
  EXPECT_DOUBLE_EQ(r.knots.back().fraction, 1.0);
  EXPECT_LT(r.entries[0].optimised_cost, r.entries[0].best_constant_cost);
  const CzLookup lookup(r);
  std::vector<double> cz(17);
  lookup.lookup({0.03, 0.015, 0.8}, cz);
  for (int k = 0; k < 17; ++k) EXPECT_DOUBLE_EQ(cz[k], r.entries[0].cz_m[k]);
}

}  // namespace
}  // namespace walk::cog_opt
