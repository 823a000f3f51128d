#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "robots.hpp"
#include "ik_test_setup.hpp"
#include "walk/ik/joint_limit_weights.hpp"
#include "walk/ik/whole_body_ik.hpp"
#include "walk/kinematics/momentum.hpp"

namespace walk::ik {
namespace {

using walk::test::smallRobot;

const IkMethod kMethods[] = {IkMethod::Rdls, IkMethod::Wln, IkMethod::Rwln};

IkOptions optionsFor(IkMethod m) {
  IkOptions o;
  o.method = m;
  o.manipulability_threshold = 1e-12;  // damping only close to a singularity
  return o;
}

// Independent check of a solution by forward kinematics.
void expectAtTargets(const Model& model, const TaskSet& tasks, const Eigen::VectorXd& q, const IkRequest& req,
                     double tol_m, double tol_rad) {
  const std::vector<IkTaskTarget> at = test::targetsAt(model, tasks, q, req.stance, req.X_WS);
  for (size_t t = 0; t < tasks.tasks.size(); ++t) {
    const TaskKind k = tasks.tasks[t].kind;
    if (k == TaskKind::AngularMomentumZ) continue;
    if (k == TaskKind::FramePosition || k == TaskKind::FramePose || k == TaskKind::Cog) {
      EXPECT_LT((at[t].p_W - req.targets[t].p_W).norm(), tol_m) << tasks.tasks[t].label;
    }
    if (k == TaskKind::FrameOrientation || k == TaskKind::FramePose) {
      EXPECT_LT(rotationError(req.targets[t].R_W, at[t].R_W).norm(), tol_rad) << tasks.tasks[t].label;
    }
    if (k == TaskKind::ChainOrientation) {
      EXPECT_LT(rotationError(req.targets[t].R_RF, at[t].R_RF).norm(), tol_rad) << tasks.tasks[t].label;
    }
  }
}

void expectInsideLimits(const Model& model, const Eigen::VectorXd& q) {
  for (int i = 0; i < model.nq(); ++i) {
    const JointLimits& lim = model.bodies[Model::bodyOfQ(i)].limits;
    EXPECT_GE(q(i), lim.q_min_rad) << model.bodies[Model::bodyOfQ(i)].joint_name;
    EXPECT_LE(q(i), lim.q_max_rad) << model.bodies[Model::bodyOfQ(i)].joint_name;
  }
}

class EachMethod : public ::testing::TestWithParam<IkMethod> {};

TEST_P(EachMethod, ReachesASwingStepWithTheFullTaskSet) {
  const Model& model = smallRobot();
  const test::Standing s = test::standing(model);
  // Hands but no head: the small robot's head point is its neck joint origin, which only the
  // torso moves, so with the pelvis orientation held a head position competes with the COG.
  const TaskSet tasks = makeBipedTaskSet(model, {"l_hand", "r_hand"});
  WholeBodyIk ik(model, tasks, optionsFor(GetParam()));
  std::vector<IkTaskTarget> targets = test::targetsAt(model, tasks, s.posture.q, Side::Left, s.posture.X_WSole[0]);
  // Lift the swing (right) foot 2 cm and move it 3 cm forward, pitch it 5 degrees; shift the COG
  // 1.5 cm to the left, over the stance foot; hands and head follow the COG.
  const Eigen::Vector3d cog_shift(0.005, 0.015, -0.003);
  targets[1].p_W += Eigen::Vector3d(0.03, 0.0, 0.02);
  targets[1].R_W = rpy(0.0, 0.0873, 0.0) * targets[1].R_W;
  for (int t = 2; t <= 4; ++t) targets[t].p_W += cog_shift;  // hands, COG
  Eigen::VectorXd q = s.posture.q;
  IkRequest req = s.request(targets);
  const IkResult& r = ik.solve(req, q);
  ASSERT_TRUE(r.success()) << ikMethodName(GetParam()) << ": " << r.message;
  EXPECT_GE(r.iterations, 2);
  EXPECT_LE(r.iterations, 12);
  EXPECT_TRUE(r.message.empty());
  expectAtTargets(model, tasks, q, req, 2e-4, 1e-3);
  expectInsideLimits(model, q);
}

TEST_P(EachMethod, UnreachableTargetFailsNamingTheTaskAndDistance) {
  const Model& model = smallRobot();
  const test::Standing s = test::standing(model);
  TaskSet tasks = makeBipedTaskSet(model, {});
  tasks.tasks.pop_back();
  WholeBodyIk ik(model, tasks, optionsFor(GetParam()));
  std::vector<IkTaskTarget> targets = test::targetsAt(model, tasks, s.posture.q, Side::Left, s.posture.X_WSole[0]);
  targets[1].p_W += Eigen::Vector3d(0.5, 0.0, 0.0);  // half a metre in front: beyond the leg's reach
  Eigen::VectorXd q = s.posture.q;
  const IkResult& r = ik.solve(s.request(targets), q);
  EXPECT_EQ(r.status, IkStatus::NotConverged);
  EXPECT_EQ(r.failed_task, 1);
  EXPECT_NE(r.message.find("swing foot pose: "), std::string::npos) << r.message;
  EXPECT_NE(r.message.find(" mm from target after 20 iterations"), std::string::npos) << r.message;
  // The distance reported is the true one.
  EXPECT_GT(r.residuals[1].position_m, 0.2);
  const double mm = std::stod(r.message.substr(std::string("swing foot pose: ").size()));
  EXPECT_NEAR(mm, r.residuals[1].position_m * 1e3, 0.01 * mm);
  expectInsideLimits(model, q);
}

TEST_P(EachMethod, JointsStayInsideLimitsWhenTheTargetNeedsMore) {
  // A hand far out of reach drives the elbow to its limit (elbow pitch <= 0) and the shoulder.
  const Model& model = smallRobot();
  const test::Standing s = test::standing(model);
  const TaskSet tasks = makeBipedTaskSet(model, {"l_hand"});
  WholeBodyIk ik(model, tasks, optionsFor(GetParam()));
  std::vector<IkTaskTarget> targets = test::targetsAt(model, tasks, s.posture.q, Side::Left, s.posture.X_WSole[0]);
  targets[2].p_W += Eigen::Vector3d(0.0, 0.3, 0.0);
  Eigen::VectorXd q = s.posture.q;
  const IkResult& r = ik.solve(s.request(targets), q);
  EXPECT_EQ(r.status, IkStatus::NotConverged) << r.message;
  EXPECT_NE(r.message.find("l_hand position"), std::string::npos) << r.message;
  expectInsideLimits(model, q);
  const int elbow = Model::qIndex(model.jointIndex("l_elbow_pitch"));
  EXPECT_LE(q(elbow), 0.0);
}

INSTANTIATE_TEST_SUITE_P(Methods, EachMethod, ::testing::ValuesIn(kMethods),
                         [](const auto& info) { return std::string(ikMethodName(info.param)); });

TEST(WholeBodyIk, StartOutsideLimitsIsReportedWithTheJoint) {
  const Model& model = smallRobot();
  const test::Standing s = test::standing(model);
  const TaskSet tasks = makeBipedTaskSet(model);
  WholeBodyIk ik(model, tasks);
  const std::vector<IkTaskTarget> targets = test::targetsAt(model, tasks, s.posture.q, Side::Left, s.posture.X_WSole[0]);
  Eigen::VectorXd q = s.posture.q;
  const int knee = Model::qIndex(model.jointIndex("r_knee_pitch"));
  q(knee) = -0.1;
  const IkResult& r = ik.solve(s.request(targets), q);
  EXPECT_EQ(r.status, IkStatus::JointLimitViolation);
  EXPECT_EQ(r.violating_joint, knee);
  EXPECT_NE(r.message.find("r_knee_pitch = -0.1"), std::string::npos) << r.message;
  EXPECT_EQ(q(knee), -0.1);  // reported, not clamped
}

TEST(WholeBodyIk, BadInputIsRejectedWithWhatIsWrong) {
  const Model& model = smallRobot();
  const TaskSet tasks = makeBipedTaskSet(model);
  WholeBodyIk ik(model, tasks);
  std::vector<IkTaskTarget> targets(3);
  IkRequest req;
  req.targets = targets;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  try {
    ik.solve(req, q);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("3 targets for 7 tasks"), std::string::npos) << e.what();
  }
  Eigen::VectorXd q_short = Eigen::VectorXd::Zero(5);
  std::vector<IkTaskTarget> ok(tasks.tasks.size());
  req.targets = ok;
  EXPECT_THROW(ik.solve(req, q_short), std::invalid_argument);
  ok[5].p_W.x() = std::nan("");
  try {
    ik.solve(req, q);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("task 5 ('COG')"), std::string::npos) << e.what();
  }
  IkOptions bad;
  bad.position_tolerance_m = 0.0;
  EXPECT_THROW(WholeBodyIk(model, tasks, bad), std::invalid_argument);
  IkOptions bad_weights;
  bad_weights.posture_weights = Eigen::VectorXd::Ones(3);
  try {
    WholeBodyIk w(model, tasks, bad_weights);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("posture_weights has 3 entries"), std::string::npos) << e.what();
  }
  bad_weights.posture_weights = Eigen::VectorXd::Ones(model.nq());
  bad_weights.posture_weights(2) = -1.0;
  EXPECT_THROW(WholeBodyIk(model, tasks, bad_weights), std::invalid_argument);
  IkOptions bad_blend;
  bad_blend.wln_direction_blend = -0.1;
  EXPECT_THROW(WholeBodyIk(model, tasks, bad_blend), std::invalid_argument);
  IkOptions conventional;
  conventional.form = JacobianForm::Conventional;
  try {
    WholeBodyIk c(model, tasks, conventional);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("angular momentum z"), std::string::npos) << e.what();
  }
}

TEST(WholeBodyIk, AngularMomentumTaskSetsTheMomentumOfTheSampleStep) {
  // A swing-foot step of one 5 ms sample with L_z = target: the momentum of the motion
  // (link by link, 2-29..2-34, with q_dot = (q - q_prev)/dt, at the solved posture) about the
  // stance sole matches. Arms free: they and the waist cancel the swing leg's yaw momentum.
  const Model& model = smallRobot();
  const test::Standing s = test::standing(model);
  const TaskSet tasks = makeBipedTaskSet(model, {});
  IkOptions o;
  o.momentum_tolerance = 1e-5;
  WholeBodyIk ik(model, tasks, o);
  std::vector<IkTaskTarget> targets = test::targetsAt(model, tasks, s.posture.q, Side::Left, s.posture.X_WSole[0]);
  const double dt = 0.005;
  targets[1].p_W += Eigen::Vector3d(0.0005, 0.0, 0.0002);  // 0.1 m/s forward
  for (const double L_target : {0.0, 1e-3}) {
    targets[3].momentum_W.z() = L_target;
    Eigen::VectorXd q = s.posture.q;
    IkRequest req = s.request(targets);
    req.q_prev = &s.posture.q;
    req.dt_s = dt;
    const IkResult& r = ik.solve(req, q);
    ASSERT_TRUE(r.success()) << r.message;
    EXPECT_LE(r.residuals[3].momentum, 1e-5);
    const Eigen::VectorXd q_dot = (q - s.posture.q) / dt;
    KinematicsData kin(model);
    forwardKinematicsFixedFoot(model, q, Side::Left, s.posture.X_WSole[0], kin);
    BodyVelocityData vel(model);
    const Momentum h = linkMomentum(model, kin, JacobianRoot::fixedFoot(Side::Left), q_dot, vel);
    const double L_z = angularMomentumAbout(h, kin.p_WCog, s.posture.X_WSole[0].p).z();
    EXPECT_NEAR(L_z, L_target, 1e-5) << "L_z target " << L_target;
    expectAtTargets(model, tasks, q, req, 2e-4, 1e-3);
  }
}

TEST(WholeBodyIk, StanceSwitchNeedsNoRebuild) {
  // The same solver serves right stance: symbolic sole frames resolve at solve time.
  const Model& model = smallRobot();
  const test::Standing s = test::standing(model);
  TaskSet tasks = makeBipedTaskSet(model, {});
  tasks.tasks.pop_back();
  WholeBodyIk ik(model, tasks);
  Eigen::VectorXd q = s.posture.q;
  std::vector<IkTaskTarget> targets = test::targetsAt(model, tasks, q, Side::Right, s.posture.X_WSole[1]);
  targets[1].p_W += Eigen::Vector3d(0.02, 0.0, 0.015);  // now the left foot swings
  IkRequest req;
  req.stance = Side::Right;
  req.X_WS = s.posture.X_WSole[1];
  req.targets = targets;
  const IkResult& r = ik.solve(req, q);
  ASSERT_TRUE(r.success()) << r.message;
  expectAtTargets(model, tasks, q, req, 2e-4, 1e-3);
}

TEST(WholeBodyIk, RdlsDampsNearTheStraightLegSingularity) {
  // Near-straight legs: the manipulability falls below h_s, damping switches on and keeps the
  // step bounded where the undamped WLN step is large.
  const Model& model = smallRobot();
  TaskSet tasks = makeBipedTaskSet(model, {});
  tasks.tasks.pop_back();
  Eigen::VectorXd q = crouchGuess(model, 1e-4);
  Pose X_WS;
  const std::vector<IkTaskTarget> at = test::targetsAt(model, tasks, q, Side::Left, X_WS);
  std::vector<IkTaskTarget> targets = at;
  targets[2].p_W.z() += 0.001;  // raise the COG by 1 mm: needs the singular direction
  IkOptions o;
  o.max_iterations = 1;
  WholeBodyIk probe(model, tasks, o);
  const double h_straight = probe.manipulability(q, Side::Left, X_WS);
  const double h_bent = probe.manipulability(test::standing(model).posture.q, Side::Left, X_WS);
  EXPECT_LT(h_straight, 1e-3 * h_bent);
  o.manipulability_threshold = 0.1 * h_bent;
  o.damping_max = 1e-3;
  IkRequest req;
  req.X_WS = X_WS;
  req.targets = targets;
  o.method = IkMethod::Rdls;
  WholeBodyIk rdls(model, tasks, o);
  Eigen::VectorXd q_rdls = q;
  rdls.solve(req, q_rdls);
  EXPECT_GT(rdls.result().damping, 0.0);
  o.method = IkMethod::Wln;
  WholeBodyIk wln(model, tasks, o);
  Eigen::VectorXd q_wln = q;
  wln.solve(req, q_wln);
  EXPECT_EQ(wln.result().damping, 0.0);
  EXPECT_LT((q_rdls - q).norm(), 0.5 * (q_wln - q).norm());
  expectInsideLimits(model, q_rdls);
  expectInsideLimits(model, q_wln);
}

TEST(WholeBodyIk, ConventionalJacobianConvergesSlowerOnTheSameTarget) {
  // (3-9) tasks: pelvis pose, swing foot pose, hands, head. The stance leg moves the pelvis; the
  // conventional Jacobian (3-1) ignores what that does to the other end-effectors.
  const Model& model = smallRobot();
  const test::Standing s = test::standing(model);
  TaskSet tasks;
  tasks.tasks.push_back({TaskKind::FramePose, -1, 0, 1.0, "pelvis pose"});
  tasks.tasks.push_back({TaskKind::FramePose, kSwingSoleFrame, -1, 1.0, "swing foot pose"});
  for (const char* f : {"l_hand", "r_hand"}) tasks.tasks.push_back({TaskKind::FramePosition, model.frameIndex(f), -1, 1.0, f});
  tasks.tasks.push_back({TaskKind::FramePosition, -1, model.bodyIndex("head"), 1.0, "head"});
  std::vector<IkTaskTarget> targets = test::targetsAt(model, tasks, s.posture.q, Side::Left, s.posture.X_WSole[0]);
  const Eigen::Vector3d shift(0.002, 0.003, -0.001);
  for (int t : {0, 2, 3, 4}) targets[t].p_W += shift;
  targets[1].p_W += Eigen::Vector3d(0.003, 0.0, 0.002);
  int iterations[2];
  for (const JacobianForm form : {JacobianForm::FixedFoot, JacobianForm::Conventional}) {
    IkOptions o;
    o.form = form;
    o.position_tolerance_m = 2e-6;
    o.orientation_tolerance_rad = 1e-5;
    o.max_iterations = 100;
    WholeBodyIk ik(model, tasks, o);
    Eigen::VectorXd q = s.posture.q;
    const IkRequest req = s.request(targets);
    const IkResult& r = ik.solve(req, q);
    ASSERT_TRUE(r.success()) << jacobianFormName(form) << ": " << r.message;
    expectAtTargets(model, tasks, q, req, 2e-6, 1e-5);
    iterations[form == JacobianForm::FixedFoot ? 0 : 1] = r.iterations;
  }
  EXPECT_LE(iterations[0], 3);
  EXPECT_GT(iterations[1], iterations[0]);
}

// Null-space objective (Liegeois): from a posture with the waist bent, repeated solves on the
// same targets keep every task within tolerance while the waist returns towards the reference;
// with posture_gain 0 the waist stays where it is.
TEST(WholeBodyIk, PostureObjectiveMovesTheRedundantJointsWithoutDisturbingTheTasks) {
  const Model& model = smallRobot();
  const test::Standing s = test::standing(model);
  TaskSet tasks = makeBipedTaskSet(model, {});
  tasks.tasks.pop_back();  // no momentum row
  int waist = -1;
  for (int i = 0; i < model.nq(); ++i)
    if (model.bodies[Model::bodyOfQ(i)].joint_name == "waist_pitch") waist = i;
  ASSERT_GE(waist, 0);
  // Bend the waist by 0.4 rad and solve the tasks there (legs compensate the COG).
  std::vector<IkTaskTarget> targets = test::targetsAt(model, tasks, s.posture.q, Side::Left, s.posture.X_WSole[0]);
  Eigen::VectorXd q_bent = s.posture.q;
  q_bent(waist) += 0.4;
  {
    WholeBodyIk ik(model, tasks, optionsFor(IkMethod::Rwln));
    const IkResult& r = ik.solve(s.request(targets), q_bent);
    ASSERT_TRUE(r.success()) << r.message;
  }
  ASSERT_GT(q_bent(waist) - s.posture.q(waist), 0.3);
  for (const double gain : {0.0, 0.2}) {
    IkOptions o = optionsFor(IkMethod::Rwln);
    o.min_iterations = 1;
    o.posture_gain = gain;
    WholeBodyIk ik(model, tasks, o);
    IkRequest req = s.request(targets);
    req.q_posture = &s.posture.q;
    Eigen::VectorXd q = q_bent;
    for (int k = 0; k < 60; ++k) {
      const IkResult& r = ik.solve(req, q);
      ASSERT_TRUE(r.success()) << "gain " << gain << ", solve " << k << ": " << r.message;
    }
    expectAtTargets(model, tasks, q, req, 2e-4, 1e-3);
    expectInsideLimits(model, q);
    const double left = std::abs(q(waist) - s.posture.q(waist));
    if (gain == 0.0) EXPECT_GT(left, 0.3) << "without the objective the waist stays bent";
    else EXPECT_LT(left, 0.05) << "the waist returns to the reference posture";
  }
}

// With the L_z row (velocity-level: the momentum of each sample's step from q_prev is 0), a yaw
// left in the waist cannot come back through the posture objective projected on every row: the
// row conserves the upper body's yaw against the legs, so the pull can only turn another joint the
// other way. With posture_moves_momentum the pull is projected on the other tasks only and the
// waist returns (docs/CAN.md "Repeated routes": chained walks left the waist, neck and arms where
// the L_z row had pushed them until a drive tripped). Every other task stays on its target.
TEST(WholeBodyIk, PostureObjectiveWithTheMomentumRowReturnsAYawedWaistOnlyWhenItMovesMomentum) {
  const Model& model = smallRobot();
  const test::Standing s = test::standing(model);
  const TaskSet tasks = makeBipedTaskSet(model, {});  // with the L_z row (the last task)
  int waist = -1;
  for (int i = 0; i < model.nq(); ++i)
    if (model.bodies[Model::bodyOfQ(i)].joint_name == "waist_yaw") waist = i;
  ASSERT_GE(waist, 0);
  const std::vector<IkTaskTarget> targets = test::targetsAt(model, tasks, s.posture.q, Side::Left, s.posture.X_WSole[0]);
  Eigen::VectorXd q_yawed = s.posture.q;
  q_yawed(waist) += 0.3;
  {
    WholeBodyIk ik(model, tasks, optionsFor(IkMethod::Rwln));
    const IkResult& r = ik.solve(s.request(targets), q_yawed);  // no q_prev: the L_z row off
    ASSERT_TRUE(r.success()) << r.message;
  }
  ASSERT_GT(q_yawed(waist) - s.posture.q(waist), 0.25);
  for (const bool moves : {false, true}) {
    SCOPED_TRACE(moves ? "posture_moves_momentum" : "projected on every row");
    IkOptions o = optionsFor(IkMethod::Rwln);
    o.min_iterations = 1;
    o.max_iterations = 1;  // one step per sample, as the controller
    o.posture_gain = 0.05;
    o.posture_moves_momentum = moves;
    WholeBodyIk ik(model, tasks, o);
    IkRequest req = s.request(targets);
    req.q_posture = &s.posture.q;
    req.dt_s = 0.005;
    Eigen::VectorXd q = q_yawed, q_prev = q_yawed;
    req.q_prev = &q_prev;
    for (int k = 0; k < 200; ++k) {
      q_prev = q;
      ik.solve(req, q);
    }
    TaskSet positional = tasks;
    positional.tasks.pop_back();
    IkRequest check = s.request(targets);
    expectAtTargets(model, positional, q, check, 2e-4, 1e-3);
    expectInsideLimits(model, q);
    const double left = std::abs(q(waist) - s.posture.q(waist));
    if (moves) EXPECT_LT(left, 0.03) << "the waist yaw returns to the reference posture";
    else EXPECT_GT(left, 0.1) << "the L_z row keeps the waist's yaw (or moves it to another joint)";
  }
}

TEST(WholeBodyIk, NotConvergedMessageNamesTheStanceAndTheJointsAtALimit) {
  const Model& model = smallRobot();
  const test::Standing s = test::standing(model);
  TaskSet tasks = makeBipedTaskSet(model, {});
  tasks.tasks.pop_back();
  IkOptions o = optionsFor(IkMethod::Rwln);
  o.max_iterations = 1;
  WholeBodyIk ik(model, tasks, o);
  std::vector<IkTaskTarget> targets = test::targetsAt(model, tasks, s.posture.q, Side::Left, s.posture.X_WSole[0]);
  targets[1].p_W += Eigen::Vector3d(0.5, 0.0, 0.0);  // beyond reach
  // Start with the waist pitch on its upper limit: its WLN weight holds it there for the step.
  Eigen::VectorXd q = s.posture.q;
  int waist = -1;
  for (int i = 0; i < model.nq(); ++i)
    if (model.bodies[Model::bodyOfQ(i)].joint_name == "waist_pitch") waist = i;
  ASSERT_GE(waist, 0);
  q(waist) = model.bodies[Model::bodyOfQ(waist)].limits.q_max_rad;
  const IkResult& r = ik.solve(s.request(targets), q);
  ASSERT_EQ(r.status, IkStatus::NotConverged);
  EXPECT_NE(r.message.find("; stance left"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("; joints at a limit: waist_pitch = "), std::string::npos) << r.message;
}

// The blended direction rule: the hard rule far from the turning point, half the weight at it,
// and no jump of the weight in between.
TEST(JointLimitWeights, BlendedDirectionRuleIsContinuousThroughTheTurningPoint) {
  Eigen::VectorXd abs_dH(1), prev(1), w(1), w_hard(1);
  prev(0) = 10.0;
  abs_dH(0) = 11.0;  // toward the limit by 10 %: beyond the 5 % blend, the full weight
  blendedChanDubeyWeights(abs_dH, prev, 0.05, w);
  chanDubeyWeights(abs_dH, prev, w_hard);
  EXPECT_DOUBLE_EQ(w(0), w_hard(0));
  abs_dH(0) = 9.0;  // away from it
  blendedChanDubeyWeights(abs_dH, prev, 0.05, w);
  EXPECT_DOUBLE_EQ(w(0), 1.0);
  abs_dH(0) = 10.0;  // the turning point
  blendedChanDubeyWeights(abs_dH, prev, 0.05, w);
  EXPECT_DOUBLE_EQ(w(0), 6.0);
  double last = 1.0;
  for (double a = 9.4; a <= 10.6; a += 0.01) {
    abs_dH(0) = a;
    blendedChanDubeyWeights(abs_dH, prev, 0.05, w);
    EXPECT_GE(w(0), last - 1e-12) << a;
    EXPECT_LT(w(0) - last, 0.5) << a;
    last = w(0);
  }
  blendedChanDubeyWeights(abs_dH, prev, 0.0, w);  // blend 0: the hard rule
  chanDubeyWeights(abs_dH, prev, w_hard);
  EXPECT_EQ(w(0), w_hard(0));
}

}  // namespace
}  // namespace walk::ik
