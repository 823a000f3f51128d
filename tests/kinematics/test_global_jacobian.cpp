// Assembly of the global Jacobian (3-38) and the task stack of (3-39).
#include <gtest/gtest.h>

#include "kinematics_fd.hpp"
#include "robots.hpp"
#include "test_models.hpp"
#include "walk/kinematics/cog_jacobian.hpp"
#include "walk/kinematics/frame_jacobian.hpp"
#include "walk/kinematics/global_jacobian.hpp"
#include "walk/kinematics/momentum.hpp"
#include "walk/kinematics/momentum_jacobian.hpp"

using namespace walk;

TEST(GlobalJacobian, BipedTaskSetHasTheRowsOf3_39) {
  for (const Model* m : {&test::smallRobot(), &test::adultRobot()}) {
    const TaskSet set = makeBipedTaskSet(*m);
    ASSERT_EQ(set.tasks.size(), 7u) << m->name;  // stance, swing, two hands, head, COG, L_z
    EXPECT_EQ(set.tasks[0].kind, TaskKind::ChainOrientation);
    EXPECT_EQ(set.tasks[1].kind, TaskKind::FramePose);
    EXPECT_EQ(set.tasks[4].label, "head position");
    EXPECT_EQ(set.rows(), 3 + 6 + 3 * 3 + 3 + 1) << m->name;
  }
  // The test biped has hands but no head.
  EXPECT_EQ(makeBipedTaskSet(test::makeTestBiped()).rows(), 3 + 6 + 2 * 3 + 3 + 1);
}

// The same TaskSet under either stance: every block equals the Jacobian it names.
TEST(GlobalJacobian, BlocksEqualTheirJacobiansForEitherStanceWithoutRebuilding) {
  const Model& m = test::smallRobot();
  const TaskSet set = makeBipedTaskSet(m);
  KinematicsData kin(m);
  GlobalJacobianWorkspace ws(m);
  MomentumData md(m);
  const int nq = m.nq();
  Eigen::MatrixXd J(set.rows(), nq);
  for (Side s : {Side::Left, Side::Right}) {
    const JacobianRoot root = JacobianRoot::fixedFoot(s);
    forwardKinematicsFixedFoot(m, test::randomPosture(m, 90 + index(s)), s, test::randomPose(3), kin);
    assembleGlobalJacobian(m, kin, root, set, ws, J);
    Eigen::MatrixXd R3(3, nq), R6(6, nq), P(3, nq), L(3, nq);
    chainOrientationJacobian(m, kin, m.frames[m.legs[index(s)].sole_frame].body, root, R3);
    EXPECT_EQ(J.middleRows(0, 3), R3);
    frameJacobian(m, kin, m.legs[index(otherSide(s))].sole_frame, root, R6);
    EXPECT_EQ(J.middleRows(3, 6), R6);
    framePositionJacobian(m, kin, m.frameIndex("l_hand"), root, R3);
    EXPECT_EQ(J.middleRows(9, 3), R3);
    framePositionJacobian(m, kin, m.frameIndex("r_hand"), root, R3);
    EXPECT_EQ(J.middleRows(12, 3), R3);
    const int head = m.bodyIndex("head");
    pointJacobian(m, kin, head, kin.X_WB[head].p, root, JacobianRows::Position, R3);
    EXPECT_EQ(J.middleRows(15, 3), R3);
    cogJacobian(m, kin, root, R3);
    EXPECT_EQ(J.middleRows(18, 3), R3);
    // Angular momentum about the support point, z row: against the link-by-link sum.
    BodyVelocityData vel(m);
    Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(nq, -1.0, 1.5);
    const Momentum h = linkMomentum(m, kin, root, v, vel);
    const double L_z = angularMomentumAbout(h, kin.p_WCog, kin.X_WF[m.legs[index(s)].sole_frame].p).z();
    EXPECT_NEAR(J.row(21).dot(v), L_z, 1e-9 * std::max(1.0, std::abs(L_z)));
  }
}

TEST(GlobalJacobian, EveryTaskKindOf3_38AssemblesInOrder) {
  const Model& m = test::adultRobot();
  TaskSet set;
  const int lh = m.frameIndex("l_hand");
  set.tasks = {{TaskKind::FrameOrientation, kStanceSoleFrame, -1, 2.0, "stance orientation"},
               {TaskKind::FramePosition, lh, -1, 0.5, "left hand"},
               {TaskKind::LinearMomentum, -1, -1, 1.0, "P"},
               {TaskKind::AngularMomentum, -1, -1, 1.0, "L"},
               {TaskKind::Cog, -1, -1, 3.0, "COG"}};
  ASSERT_EQ(set.rows(), 15);
  KinematicsData kin(m);
  forwardKinematics(m, test::randomPosture(m, 5), test::randomPose(6), kin);
  GlobalJacobianWorkspace ws(m);
  MomentumData md(m);
  const JacobianRoot root = JacobianRoot::floatingBase();
  const int nv = root.nv(m);
  Eigen::MatrixXd J(15, nv), R3(3, nv), P(3, nv), L(3, nv);
  assembleGlobalJacobian(m, kin, root, set, ws, J);
  frameOrientationJacobian(m, kin, m.legs[0].sole_frame, root, R3);
  EXPECT_EQ(J.middleRows(0, 3), R3);
  framePositionJacobian(m, kin, lh, root, R3);
  EXPECT_EQ(J.middleRows(3, 3), R3);
  momentumJacobians(m, kin, root, md, P, L);
  shiftAngularMomentumJacobian(kin.p_WCog, kin.X_WF[m.legs[0].sole_frame].p, P, L);
  EXPECT_EQ(J.middleRows(6, 3), P);
  EXPECT_LT(test::maxAbsDiff(J.middleRows(9, 3), L), 1e-12);
  cogJacobian(m, kin, root, R3);
  EXPECT_EQ(J.middleRows(12, 3), R3);
  Eigen::VectorXd w(15);
  taskRowWeights(set, w);
  EXPECT_EQ(w[0], 2.0);
  EXPECT_EQ(w[5], 0.5);
  EXPECT_EQ(w[14], 3.0);
}

TEST(GlobalJacobian, BadTasksAreRejectedNamingTheTask) {
  const Model m = test::makeTestBiped();
  KinematicsData kin(m);
  forwardKinematics(m, Eigen::VectorXd::Zero(m.nq()), Pose{}, kin);
  GlobalJacobianWorkspace ws(m);
  auto message = [&](const TaskSet& set, int cols) {
    Eigen::MatrixXd J(set.rows(), cols);
    try {
      assembleGlobalJacobian(m, kin, JacobianRoot::fixedFoot(Side::Left), set, ws, J);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  TaskSet bad_frame;
  bad_frame.tasks = {{TaskKind::Cog, -1, -1, 1.0, "COG"}, {TaskKind::FramePose, 99, -1, 1.0, "wrist"}};
  EXPECT_NE(message(bad_frame, m.nq()).find("task 1 ('wrist'): frame index 99"), std::string::npos)
      << message(bad_frame, m.nq());
  TaskSet bad_weight;
  bad_weight.tasks = {{TaskKind::Cog, -1, -1, 0.0, "COG"}};
  EXPECT_NE(message(bad_weight, m.nq()).find("weight must be positive"), std::string::npos);
  TaskSet good;
  good.tasks = {{TaskKind::Cog, -1, -1, 1.0, "COG"}};
  EXPECT_NE(message(good, m.nq() + 6).find("expected 3 x 18"), std::string::npos) << message(good, m.nq() + 6);
  const Model tree = test::makeRandomTree(2, 5);
  EXPECT_THROW(makeBipedTaskSet(tree), std::invalid_argument);
}
