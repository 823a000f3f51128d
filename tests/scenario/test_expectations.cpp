// The expectations checker and the planner-model mass error.
#include <gtest/gtest.h>

#include "robots.hpp"
#include "walk/scenario/expectations.hpp"
#include "walk/scenario/mass_error.hpp"

namespace walk::scenario {
namespace {

RunOutcome goodRun() {
  RunOutcome o;
  o.completed = true;
  o.goal = {0.45, 0.0, 0.0};
  o.final_feet_middle = {0.44, 0.01};
  o.zmp_error.add({0, 0, 0}, {0.01, 0, 0});
  o.zmp_error.add({0, 0, 0}, {0.0, 0.03, 0});
  return o;
}

const ExpectationResult* find(const Verdict& v, const std::string& name) {
  for (const auto& r : v.results) {
    if (r.name == name) return &r;
  }
  return nullptr;
}

TEST(Expectations, AllMet) {
  Expectations e;
  e.max_mean_zmp_error_m = 0.025;
  e.max_zmp_error_m = 0.035;
  const Verdict v = checkExpectations(e, goodRun());
  EXPECT_TRUE(v.passed) << v.summary();
  EXPECT_EQ(v.results.size(), 5u);
  EXPECT_EQ(v.summary(), "all expectations met");
  EXPECT_NEAR(find(v, "goal")->measured, std::hypot(0.01, 0.01), 1e-12);
  EXPECT_NEAR(find(v, "mean_zmp_error")->measured, 0.02, 1e-12);
  EXPECT_NEAR(find(v, "max_zmp_error")->measured, 0.03, 1e-12);
}

TEST(Expectations, GoalMissedNamesTheDistance) {
  RunOutcome o = goodRun();
  o.final_feet_middle = {0.30, 0.0};
  const Verdict v = checkExpectations(Expectations{}, o);
  EXPECT_FALSE(v.passed);
  EXPECT_FALSE(find(v, "goal")->passed);
  EXPECT_NE(v.summary().find("0.150 m from the goal (0.450, 0.000) m, tolerance 0.050 m"), std::string::npos)
      << v.summary();
}

TEST(Expectations, FallAndIncompleteFail) {
  RunOutcome o = goodRun();
  o.fell = true;
  o.completed = false;
  o.fall_description = "t = 2.000 s: link 'l_knee' touched 'ground'";
  const Verdict v = checkExpectations(Expectations{}, o);
  EXPECT_FALSE(v.passed);
  EXPECT_FALSE(find(v, "no_fall")->passed);
  EXPECT_FALSE(find(v, "complete")->passed);
  EXPECT_NE(v.summary().find("l_knee"), std::string::npos);
  Expectations lax;
  lax.no_fall = false;
  lax.complete = false;
  EXPECT_EQ(find(checkExpectations(lax, o), "no_fall"), nullptr);
}

TEST(Expectations, ControllerErrorIsReported) {
  RunOutcome o = goodRun();
  o.completed = false;
  o.controller_failed = true;
  o.controller_error = "IK diverged at cycle 12";
  const Verdict v = checkExpectations(Expectations{}, o);
  EXPECT_NE(find(v, "complete")->detail.find("IK diverged at cycle 12"), std::string::npos);
}

TEST(Expectations, ZmpBoundsFailWhenExceededOrUnmeasured) {
  Expectations e;
  e.max_mean_zmp_error_m = 0.015;
  EXPECT_FALSE(checkExpectations(e, goodRun()).passed);
  RunOutcome none = goodRun();
  none.zmp_error = ZmpErrorStats{};
  e.max_mean_zmp_error_m = 1.0;
  const Verdict v = checkExpectations(e, none);
  EXPECT_FALSE(v.passed);
  EXPECT_EQ(find(v, "mean_zmp_error")->detail, "no valid measured-ZMP sample");
}

TEST(MassError, EveryLinkWithinTheFractionAndSeeded) {
  const Model& m = walk::test::smallRobot();
  const Model a = perturbMasses(m, 0.1, 42), b = perturbMasses(m, 0.1, 42), c = perturbMasses(m, 0.1, 43);
  bool any_different = false, seed_matters = false;
  for (std::size_t i = 0; i < m.bodies.size(); ++i) {
    const double r = a.bodies[i].mass_kg / m.bodies[i].mass_kg;
    EXPECT_GE(r, 0.9 - 1e-12);
    EXPECT_LE(r, 1.1 + 1e-12);
    EXPECT_NEAR(a.bodies[i].I_Com_B(0, 0) / m.bodies[i].I_Com_B(0, 0), r, 1e-9);
    EXPECT_EQ(a.bodies[i].mass_kg, b.bodies[i].mass_kg);
    any_different = any_different || std::abs(r - 1.0) > 0.01;
    seed_matters = seed_matters || a.bodies[i].mass_kg != c.bodies[i].mass_kg;
  }
  EXPECT_TRUE(any_different);
  EXPECT_TRUE(seed_matters);
  double total = 0.0;
  for (const Body& body : a.bodies) total += body.mass_kg;
  EXPECT_NEAR(a.total_mass_kg, total, 1e-12);
  EXPECT_EQ(perturbMasses(m, 0.0, 1).total_mass_kg, m.total_mass_kg);
  EXPECT_THROW(perturbMasses(m, 1.0, 1), std::invalid_argument);
}

}  // namespace
}  // namespace walk::scenario
