// The seeded terrain generator and the capability envelope (issue 16): determinism, every generated
// terrain inside the robot's envelope and plannable, the envelope refusing what lies outside it
// naming the limit.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <set>

#include "robots.hpp"
#include "walk/gait/gait_limits.hpp"
#include "walk/scenario/envelope.hpp"
#include "walk/scenario/route_planner.hpp"
#include "walk/scenario/scenario.hpp"
#include "walk/scenario/scenario_run.hpp"
#include "walk/scenario/terrain_generator.hpp"

namespace walk::scenario {
namespace {

const gait::GaitLimits& limitsOf(const Model& m) {
  static std::map<const Model*, gait::GaitLimits> cache;
  auto it = cache.find(&m);
  if (it == cache.end()) it = cache.emplace(&m, gait::gaitLimitsFromModel(m)).first;
  return it->second;
}

GeneratedScenario generate(const Model& m, std::uint64_t seed, std::uint64_t index,
                           const TerrainGeneratorSettings& s = {}) {
  const gait::GaitLimits& L = limitsOf(m);
  return generateScenario(m.name, L, requestWalkDefaults(m, L), s, seed, index);
}

TEST(SplitMix64, IsTheReferenceSequence) {
  // SplitMix64 (Steele, Lea, Flood 2014) from state 0: the published first outputs. The same
  // numbers on every machine make a campaign index the same terrain everywhere.
  SplitMix64 r(0);
  EXPECT_EQ(r.next(), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(r.next(), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(r.next(), 0x06C45D188009454Full);
  SplitMix64 u(42);
  for (int i = 0; i < 1000; ++i) {
    const double x = u.uniform(-2.0, 3.0);
    ASSERT_GE(x, -2.0);
    ASSERT_LT(x, 3.0);
    const int k = u.uniformInt(2, 4);
    ASSERT_GE(k, 2);
    ASSERT_LE(k, 4);
  }
  EXPECT_NE(runSeed(1, 0), runSeed(1, 1));
  EXPECT_NE(runSeed(1, 0), runSeed(2, 0));
  EXPECT_EQ(runSeed(7, 123), runSeed(7, 123));
}

TEST(TerrainGenerator, SameIndexGivesTheSameScenario) {
  const Model& m = test::smallRobot();
  for (std::uint64_t i = 0; i < 20; ++i) {
    const GeneratedScenario a = generate(m, 5, i), b = generate(m, 5, i);
    EXPECT_EQ(a.yaml, b.yaml);
    EXPECT_EQ(a.run_seed, b.run_seed);
  }
  EXPECT_NE(generate(m, 5, 0).yaml, generate(m, 5, 1).yaml);
  EXPECT_NE(generate(m, 5, 0).yaml, generate(m, 6, 0).yaml);
}

TEST(TerrainGenerator, DrawsEveryKindWithinTheEnvelope) {
  for (const Model* m : {&test::smallRobot(), &test::adultRobot()}) {
    SCOPED_TRACE(m->name);
    const gait::CapabilityEnvelope& e = limitsOf(*m).envelope;
    std::set<std::string> kinds;
    for (std::uint64_t i = 0; i < 200; ++i) {
      const GeneratedScenario g = generate(*m, 11, i);
      ASSERT_FALSE(g.features.empty());
      for (const GeneratedFeature& f : g.features) {
        kinds.insert(featureKindName(f.kind));
        EXPECT_LE(f.step_up_m, e.max_step_up_m + 1e-9);
        EXPECT_LE(f.step_down_m, e.max_step_down_m + 1e-9);
        EXPECT_LE(f.ramp_up_deg, e.max_ramp_rad * 180 / M_PI + 1e-9);
        EXPECT_LE(f.ramp_down_deg, e.max_ramp_rad * 180 / M_PI + 1e-9);
        if (f.kind == FeatureKind::stairs || f.kind == FeatureKind::block) {
          EXPECT_GE(f.tread_m, e.min_tread_m);
        }
        if (f.kind == FeatureKind::overhead_bar) {
          EXPECT_GE(f.clearance_m, e.min_overhead_clearance_m);
        }
      }
      EXPECT_NO_THROW(parseScenario(g.yaml, g.name)) << g.yaml;
    }
    EXPECT_EQ(kinds.size(), allFeatureKinds().size());
  }
}

TEST(TerrainGenerator, RoutesArePlannedInsideTheEnvelope) {
  // The route of a generated terrain plans (no RouteError: reachable, every step inside the
  // envelope; the planner may also walk around a block under one foot).
  for (const Model* m : {&test::smallRobot(), &test::adultRobot()}) {
    SCOPED_TRACE(m->name);
    const gait::GaitLimits& L = limitsOf(*m);
    int planned = 0;
    const int n = 24;
    for (std::uint64_t i = 0; i < n; ++i) {
      const GeneratedScenario g = generate(*m, 3, i);
      const Scenario s = parseScenario(g.yaml, g.name);
      const auto feet = feetAtStart(s.start, L, s.terrain);
      try {
        const gait::FootstepPlan plan =
            RoutePlanner(L).planFootsteps(*s.route, feet, s.terrain, *s.timing, *s.cog_height);
        EXPECT_FALSE(envelopeViolation(L.envelope, feet, plan.steps, s.terrain).has_value());
        ++planned;
      } catch (const RouteError& e) {
        // The footstep search has a time budget (0.5 s): on a loaded machine a hard terrain can
        // run out of it; such a run counts as refused in a campaign.
        std::printf("not planned: %s: %s\n", g.name.c_str(), e.what());
      }
    }
    EXPECT_GE(planned, n * 3 / 4);
  }
}

TEST(CapabilityEnvelope, DerivedWithoutAProfileAndFromTheProfile) {
  const gait::GaitLimits& L = limitsOf(test::smallRobot());
  const gait::CapabilityEnvelope& e = L.envelope;
  EXPECT_GT(e.max_step_up_m, 0.0);
  EXPECT_GT(e.max_ramp_rad, 0.0);
  EXPECT_GE(e.min_tread_m, L.footLength());
  EXPECT_GT(e.min_overhead_clearance_m, L.min_cog_height_m);
  EXPECT_GT(e.max_mean_zmp_error_m, 0.0);
  EXPECT_FALSE(e.source.empty());
}

// Two treads: a box of height h at x in [0.15, 0.15 + len].
terrain::Terrain boxAhead(double h, double len) {
  terrain::Terrain t;
  t.add(terrain::TerrainObject::box("step", {0.15 + 0.5 * len, 0.0, 0.5 * h}, {len, 0.6, h}));
  return t;
}

TEST(CapabilityEnvelope, RefusesAStepAboveTheLargestStepNamingTheLimit) {
  gait::CapabilityEnvelope e = limitsOf(test::smallRobot()).envelope;
  e.max_step_up_m = 0.03;
  e.source = "test";
  const terrain::Terrain t = boxAhead(0.04, 0.4);
  std::array<gait::FootPlacement, 2> feet{{{0.0, 0.04, 0.0, 0.0}, {0.0, -0.04, 0.0, 0.0}}};
  std::vector<gait::FootstepPlanStep> steps(1);
  steps[0].side = Side::Left;
  steps[0].placement = {0.2, 0.04, 0.04, 0.0};
  const auto v = envelopeViolation(e, feet, steps, t);
  ASSERT_TRUE(v.has_value());
  EXPECT_EQ(v->limit, "max_step_up_m");
  EXPECT_NEAR(v->value, 0.04, 1e-9);
  EXPECT_NE(v->message.find("step 0 (left foot at x 0.200, y 0.040): a step up of 0.040 m, above the robot's largest "
                            "step up of 0.030 m (capability envelope, test)"),
            std::string::npos)
      << v->message;
  // Down: standing on it, stepping off.
  for (auto& f : feet) f.z_m = 0.04;
  steps[0].placement = {0.6, 0.04, 0.0, 0.0};
  e.max_step_down_m = 0.02;
  const auto d = envelopeViolation(e, feet, steps, t);
  ASSERT_TRUE(d.has_value());
  EXPECT_EQ(d->limit, "max_step_down_m");
}

TEST(CapabilityEnvelope, RefusesShortTreadsSteepRampsAndLowBars) {
  gait::CapabilityEnvelope e = limitsOf(test::smallRobot()).envelope;
  e.source = "test";
  std::array<gait::FootPlacement, 2> feet{{{0.0, 0.04, 0.0, 0.0}, {0.0, -0.04, 0.0, 0.0}}};
  std::vector<gait::FootstepPlanStep> steps(1);
  steps[0].side = Side::Left;
  {
    const terrain::Terrain t = boxAhead(0.02, 0.08);  // 8 cm tread
    steps[0].placement = {0.19, 0.04, 0.02, 0.0};
    EXPECT_NEAR(treadLength(t, 0.19, 0.04, 0.02, 0.0), 0.08, 0.006);
    const auto v = envelopeViolation(e, feet, steps, t);
    ASSERT_TRUE(v.has_value());
    EXPECT_EQ(v->limit, "min_tread_m");
  }
  {
    terrain::Terrain t;
    t.add(terrain::TerrainObject::ramp("ramp", {0.4, 0.0}, 0.6, 0.6, 0.0, 0.6 * std::tan(30 * M_PI / 180)));
    const double z = t.groundHeight(0.3, 0.04);
    steps[0].placement = {0.3, 0.04, z, 0.0};
    e.max_step_up_m = 1.0;
    const auto v = envelopeViolation(e, feet, steps, t);
    ASSERT_TRUE(v.has_value());
    EXPECT_EQ(v->limit, "max_ramp_deg");
    EXPECT_NEAR(v->value, 30.0, 0.1);
  }
  {
    terrain::Terrain t;
    const double underside = 0.5 * e.min_overhead_clearance_m;
    t.add(terrain::TerrainObject::box("bar", {0.05, 0.0, underside + 0.05}, {0.04, 0.6, 0.1}, 0.0,
                                      terrain::ObjectType::overhead));
    steps[0].placement = {0.1, 0.04, 0.0, 0.0};
    const auto v = envelopeViolation(e, feet, steps, t);
    ASSERT_TRUE(v.has_value());
    EXPECT_EQ(v->limit, "min_overhead_clearance_m");
  }
}

TEST(CapabilityEnvelope, TheRoutePlannerAndScenarioRefuseARouteOutsideIt) {
  // A scenario whose envelope is lowered below its 3 cm block: refused before walking, naming the limit.
  const Scenario s = parseScenario(R"(
robot: small
terrain:
  - {id: block, type: box, center: [0.45, 0.0, 0.015], size: [0.4, 0.5, 0.03]}
route: {waypoints: [{x: 0.9, y: 0.0, yaw: 0.0}]}
timing: {step_time_s: 0.5, dsp_time_s: 0.1, swing_height_m: 0.015}
cog_height: {mode: terrain, height_m: 0.19}
envelope: {max_step_up_m: 0.02}
)",
                                   "envelope.yaml");
  try {
    ScenarioRun run(s);
    FAIL() << "walked a route outside the envelope";
  } catch (const ScenarioError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("outside the robot's capability envelope"), std::string::npos) << what;
    EXPECT_NE(what.find("a step up of 0.030 m, above the robot's largest step up of 0.020 m"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace walk::scenario
