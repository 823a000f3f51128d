// Fall detection: a limp or pushed robot falls and the detector names the link that hit the
// ground; a standing robot does not fall (test_standing.cpp).
#include <gtest/gtest.h>

#include "sim_test_helpers.hpp"

namespace walk::sim {
namespace {

bool isFoot(const Model& model, const std::string& link) {
  return link == model.bodies[model.legs[0].foot_body].name || link == model.bodies[model.legs[1].foot_body].name;
}

void expectFallReport(const Model& model, const test::StandingRig& rig, double before_s) {
  ASSERT_TRUE(rig.fall->fallen());
  const FallReport& r = *rig.fall->report();
  EXPECT_GT(r.t_s, 0.0);
  EXPECT_LT(r.t_s, before_s);
  EXPECT_FALSE(isFoot(model, r.link)) << r.link;
  EXPECT_GE(model.bodyIndex(r.link), 0) << r.link;
  if (r.reason == FallReport::Reason::LinkContact) {
    EXPECT_EQ(r.terrain_id, "ground");
  }
  std::printf("fall at %.3f s: %s, %s (pelvis %.3f m)\n", r.t_s, reasonName(r.reason), r.link.c_str(), r.pelvis_height_m);
}

TEST(FallDetector, LimpRobotCollapses) {
  for (const std::string name : {"small", "adult"}) {
    const Model& model = test::robot(name);
    test::StandingRig rig(model);
    rig.command.kp.setZero();
    rig.command.kd.setZero();
    rig.motors.write(rig.command);
    rig.run(3.0);
    expectFallReport(model, rig, 3.0);
  }
}

TEST(FallDetector, PushedRobotFallsOverAndTheLinkIsNamed) {
  const Model& model = test::robot("small");
  test::StandingRig rig(model);
  // A hard shove: the whole robot gets 1.5 m/s forward at the pelvis and a forward pitch rate.
  Eigen::VectorXd q(model.nq()), q_dot(model.nq());
  rig.world.jointState(q, q_dot);
  rig.world.setRobotState(q, q_dot, rig.world.pelvisPose(), Eigen::Vector3d(1.5, 0.0, 0.0),
                          Eigen::Vector3d(0.0, 6.0, 0.0));
  // A second detector with a low pelvis threshold (10 %): the first thing it sees is a link on
  // the ground, which it names while that link touches.
  FallParams low;
  low.pelvis_height_fraction = 0.1;
  FallDetector link_first(rig.world, rig.placement.pelvis_height_m, low);
  for (int cycle = 0; cycle < 600 && !link_first.fallen(); ++cycle) {
    rig.runner->runCycle();
    link_first.check();
  }
  expectFallReport(model, rig, 3.0);
  ASSERT_TRUE(link_first.fallen());
  const FallReport& r = *link_first.report();
  EXPECT_EQ(r.reason, FallReport::Reason::LinkContact);
  EXPECT_FALSE(isFoot(model, r.link)) << r.link;
  EXPECT_TRUE(rig.world.bodyContact(model.bodyIndex(r.link)).touches_terrain) << r.link;
  std::printf("first link on the ground: %s at %.3f s\n", r.link.c_str(), r.t_s);
  // The report stays latched.
  const FallReport first = *rig.fall->report();
  rig.run(0.1);
  EXPECT_EQ(rig.fall->report()->t_s, first.t_s);
}

TEST(FallDetector, PelvisBelowTheThreshold) {
  const Model& model = test::robot("small");
  test::StandingRig rig(model);
  // Standing 0.244 m high; a detector told the standing height is 1 m sees the pelvis at 24 %.
  FallDetector detector(rig.world, 1.0);
  rig.run(0.05);
  EXPECT_TRUE(detector.check());
  EXPECT_EQ(detector.report()->reason, FallReport::Reason::PelvisLow);
  EXPECT_EQ(detector.report()->link, "pelvis");
  EXPECT_NEAR(detector.report()->pelvis_height_m, rig.placement.pelvis_height_m, 0.005);
  EXPECT_FALSE(rig.fall->fallen());  // the rig's own detector (true standing height) does not fire
  EXPECT_THROW(FallDetector(rig.world, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace walk::sim
