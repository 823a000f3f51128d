#include <gtest/gtest.h>

#include "test_models.hpp"
#include "walk/kinematics/forward_kinematics.hpp"

using namespace walk;

TEST(ModelTree, RandomTreesAreDepthFirstWithContiguousSubtrees) {
  for (std::uint32_t seed = 1; seed <= 20; ++seed) {
    const Model m = test::makeRandomTree(seed, 15);
    for (int b = 1; b < static_cast<int>(m.bodies.size()); ++b) {
      EXPECT_LT(m.bodies[b].parent, b);
      EXPECT_TRUE(m.inSubtree(m.bodies[b].parent, b));
    }
  }
}

TEST(ModelTree, BipedLegsAreFound) {
  const Model m = test::makeTestBiped();
  ASSERT_TRUE(m.hasLegs());
  EXPECT_EQ(m.nq(), 18);
  EXPECT_EQ(m.bodies[m.legs[0].body[3]].joint_name, "l_knee_pitch");
  EXPECT_EQ(m.frames[m.legs[1].sole_frame].name, "r_sole");
}

TEST(ModelTree, FinalizeRejectsNonPositiveMassNamingTheLink) {
  Model m = test::makeTestBiped();
  m.bodies[3].mass_kg = 0.0;
  try {
    m.finalize();
    FAIL() << "accepted a zero mass";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find(m.bodies[3].name), std::string::npos) << e.what();
  }
}

TEST(ForwardKinematics, FixedFootPlacesTheSoleExactly) {
  const Model m = test::makeTestBiped();
  KinematicsData d(m);
  Pose X_WS;
  X_WS.R = rpy(0.1, -0.2, 0.7);
  X_WS.p = {0.3, -0.1, 0.05};
  forwardKinematicsFixedFoot(m, test::randomPosture(m, 7), Side::Right, X_WS, d);
  const Pose X = framePose(m, d, m.legs[1].sole_frame);
  EXPECT_LT((X.R - X_WS.R).norm(), 1e-12);
  EXPECT_LT((X.p - X_WS.p).norm(), 1e-12);
}
