// A robot is data: legs, feet and soles found from the kinematic tree, joint roles and senses
// from the axes, package:// through ROS's rules, <mimic> joints held, a massless root merged, a
// robot profile beside the URDF; JVRC-1 (../shared/robots/jvrc_description, BSD-2) loads unedited.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>

#include <unistd.h>

#include "robot_variants.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/robot_facts.hpp"
#include "walk/model/urdf_loader.hpp"

using namespace walk;
namespace fs = std::filesystem;

namespace {

class RobotFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("walk_generality_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path dir_;
};

std::string jvrcUrdf() { return test::sharedRobotsDir() + "/jvrc_description/urdf/jvrc1.urdf"; }

#define SKIP_WITHOUT_JVRC()                                                                              \
  if (!fs::exists(jvrcUrdf())) GTEST_SKIP() << "JVRC-1 not found at " << jvrcUrdf() << " (<repo root>/../shared/robots)"

std::string roleJoint(const Model& m, Side s, LegJoint j) {
  return m.bodies[m.legs[index(s)].body[static_cast<int>(j)]].joint_name;
}

std::string expectThrows(const std::function<void()>& f) {
  try {
    f();
  } catch (const ModelError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ModelError";
  return "";
}

TEST(LegDiscovery, ShippedRobotsKeepTheirNamedLegsWithPlusAxes) {
  for (const char* name : {"small", "adult"}) {
    const Model m = loadRobot(name);
    ASSERT_TRUE(m.hasLegs()) << name;
    for (Side s : {Side::Left, Side::Right}) {
      EXPECT_FALSE(m.legs[index(s)].sole_derived);
      for (double sign : m.legs[index(s)].axis_sign) EXPECT_EQ(sign, 1.0) << name;
    }
    EXPECT_GT(m.leg_length_m, 0.0);
    EXPECT_TRUE(walkProblems(m).empty()) << name << ": " << walkProblems(m).front();
  }
}

TEST_F(RobotFiles, MirroredAxesAreFoundWithTheirSigns) {
  const Model ref = loadRobot("small");
  const Model m = loadUrdf(test::writeRobot(dir_, "small_mirrored", test::mirroredSmallUrdf()));
  ASSERT_TRUE(m.hasLegs());
  const Leg& r = m.legs[index(Side::Right)];
  EXPECT_EQ(r.sign(LegJoint::HipPitch), -1.0);
  EXPECT_EQ(r.sign(LegJoint::KneePitch), -1.0);
  EXPECT_EQ(r.sign(LegJoint::AnklePitch), -1.0);
  EXPECT_EQ(r.sign(LegJoint::HipRoll), 1.0);
  EXPECT_EQ(m.legs[index(Side::Left)].sign(LegJoint::KneePitch), 1.0);
  // The same posture: q = sign * q_ref gives the same sole pose.
  Eigen::VectorXd q_ref = Eigen::VectorXd::Zero(ref.nq());
  for (const Leg& leg : ref.legs) {
    q_ref(leg.q(LegJoint::HipPitch)) = -0.3;
    q_ref(leg.q(LegJoint::KneePitch)) = 0.6;
    q_ref(leg.q(LegJoint::AnklePitch)) = -0.3;
  }
  Eigen::VectorXd q = q_ref;
  for (LegJoint j : {LegJoint::HipPitch, LegJoint::KneePitch, LegJoint::AnklePitch}) q(r.q(j)) = -q(r.q(j));
  KinematicsData a(ref), b(m);
  forwardKinematics(ref, q_ref, Pose::Identity(), a);
  forwardKinematics(m, q, Pose::Identity(), b);
  EXPECT_LT((framePose(ref, a, ref.legs[1].sole_frame).p - framePose(m, b, m.legs[1].sole_frame).p).norm(), 1e-12);
  EXPECT_TRUE(walkProblems(m).empty());
}

TEST_F(RobotFiles, RenamedJointsAreFoundFromTheTree) {
  const Model ref = loadRobot("small");
  const Model m = loadUrdf(test::writeRobot(dir_, "small_renamed", test::renamedSmallUrdf()));
  ASSERT_TRUE(m.hasLegs()) << m.legs_note;
  EXPECT_EQ(m.jointIndex("l_hip_yaw"), -1);
  for (Side s : {Side::Left, Side::Right})
    for (int j = 0; j < 6; ++j)
      EXPECT_EQ(m.legs[index(s)].body[j], ref.legs[index(s)].body[j]) << sideName(s) << " role " << j;
  const RobotFacts facts = computeRobotFacts(m);
  EXPECT_EQ(facts.dof_per_group[static_cast<int>(JointGroup::Legs)], 12);
}

TEST_F(RobotFiles, SoleIsPlacedOnTheFootsLowestFaceWhenTheUrdfHasNone) {
  const Model ref = loadRobot("small");
  std::string u = test::smallUrdfText();
  for (const char* side : {"l", "r"}) {
    u = std::regex_replace(u, std::regex("<joint name=\"" + std::string(side) + "_sole_joint\"[\\s\\S]*?</joint>"), "");
    u = std::regex_replace(u, std::regex("<link name=\"" + std::string(side) + "_sole\"/>"), "");
  }
  const Model m = loadUrdf(test::writeRobot(dir_, "small_no_soles", u, false));
  ASSERT_TRUE(m.hasLegs()) << m.legs_note;
  KinematicsData a(ref), b(m);
  forwardKinematics(ref, Eigen::VectorXd::Zero(ref.nq()), Pose::Identity(), a);
  forwardKinematics(m, Eigen::VectorXd::Zero(m.nq()), Pose::Identity(), b);
  for (Side s : {Side::Left, Side::Right}) {
    EXPECT_TRUE(m.legs[index(s)].sole_derived);
    // The shipped sole is 25 mm below the ankle on the foot box's bottom face; the derived one is
    // on the same face, at its centre (the box reaches 10 mm further forward than back).
    const Pose X_ref = framePose(ref, a, ref.legs[index(s)].sole_frame), X = framePose(m, b, m.legs[index(s)].sole_frame);
    EXPECT_NEAR(X.p.z(), X_ref.p.z(), 1e-6) << sideName(s);
    EXPECT_NEAR(X.p.y(), X_ref.p.y(), 1e-6) << sideName(s);
    EXPECT_NEAR(X.p.x(), X_ref.p.x() + 0.01, 1e-6) << sideName(s);
    EXPECT_LT((X.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
}

TEST_F(RobotFiles, SoleAboveTheFootIsReportedNamingTheFrame) {
  std::string u = test::smallUrdfText();
  u = test::editJoint(u, "l_sole_joint", [](std::string e) {
    return std::regex_replace(e, std::regex("xyz=\"0 0 -0.025\""), "xyz=\"0 0 0\"");
  });
  const Model m = loadUrdf(test::writeRobot(dir_, "small_high_sole", u));
  const std::vector<std::string> p = walkProblems(m);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("frame 'l_sole'"), std::string::npos) << p[0];
  EXPECT_NE(p[0].find("above the lowest point"), std::string::npos) << p[0];
}

TEST_F(RobotFiles, PlaceholderLimitsAreReportedAndDoNotSetServoEffort) {
  std::string u = test::smallUrdfText();
  u = test::editJoint(u, "l_knee_pitch", [](std::string e) {
    return std::regex_replace(e, std::regex("effort=\"[0-9.]+\""), "effort=\"1000\"");
  });
  const Model m = loadUrdf(test::writeRobot(dir_, "small_placeholder", u));
  const std::vector<std::string> limits = placeholderLimits(m);
  ASSERT_EQ(limits.size(), 1u);
  EXPECT_NE(limits[0].find("joint 'l_knee_pitch'"), std::string::npos);
  const int knee = m.jointIndex("l_knee_pitch");
  EXPECT_LT(m.servoEffortNm(knee), 100.0);
  EXPECT_NEAR(m.servoEffortNm(knee), m.total_mass_kg * 9.81 * 0.5 * m.leg_length_m, 1e-9);
  EXPECT_EQ(m.servoEffortNm(m.jointIndex("r_knee_pitch")), m.bodies[m.jointIndex("r_knee_pitch")].limits.effort_max_Nm);
  const std::vector<std::string> p = walkProblems(m);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("joint 'l_knee_pitch'"), std::string::npos);
}

TEST_F(RobotFiles, LegsThatCannotBeFoundAreExplainedNotThrown) {
  // A hip pitch axis turned to x: the tree has two 6-joint chains, but the hip has two roll joints.
  std::string u = test::renamedSmallUrdf();
  const std::size_t knee = u.find("<axis xyz=\"0 1 0\"/>", u.find("<joint name=\"J3_L\""));
  u.replace(knee, std::string("<axis xyz=\"0 1 0\"/>").size(), "<axis xyz=\"1 0 0\"/>");
  const Model m = loadUrdf(test::writeRobot(dir_, "small_bad_knee", u));
  EXPECT_FALSE(m.hasLegs());
  EXPECT_NE(m.legs_note.find("'J3_L'"), std::string::npos) << m.legs_note;
  const std::vector<std::string> p = walkProblems(m);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("no legs found"), std::string::npos);
}

TEST_F(RobotFiles, PackageUrlsResolveThroughTheFoldersAboveAndRosPackagePath) {
  const fs::path pkg = dir_ / "src" / "my_robot";
  fs::create_directories(pkg / "urdf");
  fs::create_directories(pkg / "meshes");
  std::ofstream(pkg / "package.xml") << "<package><name>my_robot</name></package>";
  fs::copy_file(std::string(WALK_SOURCE_DIR) + "/meshes/small/pelvis.stl", pkg / "meshes" / "pelvis.stl");
  EXPECT_EQ(findRosPackage("my_robot", (pkg / "urdf").string()), pkg.lexically_normal().string());
  EXPECT_EQ(resolveMeshPath("package://my_robot/meshes/pelvis.stl", (pkg / "urdf").string()),
            (pkg / "meshes" / "pelvis.stl").lexically_normal().string());
  // From elsewhere: only through ROS_PACKAGE_PATH.
  const std::string elsewhere = (dir_ / "elsewhere").string();
  const char* old = std::getenv("ROS_PACKAGE_PATH");
  const std::string saved = old ? old : "";
  ::unsetenv("ROS_PACKAGE_PATH");
  const std::string err = expectThrows([&] { resolveMeshPath("package://my_robot/meshes/pelvis.stl", elsewhere); });
  EXPECT_NE(err.find("unknown package 'my_robot'"), std::string::npos) << err;
  ::setenv("ROS_PACKAGE_PATH", ("/nonexistent:" + (dir_ / "src").string()).c_str(), 1);
  EXPECT_EQ(findRosPackage("my_robot", elsewhere), pkg.lexically_normal().string());
  if (old) ::setenv("ROS_PACKAGE_PATH", saved.c_str(), 1); else ::unsetenv("ROS_PACKAGE_PATH");
}

TEST_F(RobotFiles, RobotIsANameOrAUrdfPath) {
  EXPECT_EQ(resolveRobotUrdf("small"), robotUrdfPath("small"));
  const std::string path = test::writeRobot(dir_, "copy", test::smallUrdfText());
  EXPECT_EQ(resolveRobotUrdf("copy.urdf", dir_.string()), path);
  EXPECT_EQ(loadRobot(path).profile.hand_frames, (std::vector<std::string>{"l_hand", "r_hand"}));
  const std::string err = expectThrows([] { resolveRobotUrdf("tiny"); });
  EXPECT_NE(err.find("robot 'tiny'"), std::string::npos) << err;
}

TEST_F(RobotFiles, ProfileErrorsNameTheFileAndTheKey) {
  const std::string path = test::writeRobot(dir_, "p", test::smallUrdfText(), false);
  std::ofstream(dir_ / "p.profile.yaml") << "request: {step_time_s: fast}\n";
  std::string err = expectThrows([&] { loadUrdf(path); });
  EXPECT_NE(err.find("p.profile.yaml"), std::string::npos) << err;
  EXPECT_NE(err.find("request.step_time_s"), std::string::npos) << err;
  std::ofstream(dir_ / "p.profile.yaml") << "hands: [l_hand]\n";
  err = expectThrows([&] { loadUrdf(path); });
  EXPECT_NE(err.find("hands: unknown key"), std::string::npos) << err;
  std::ofstream(dir_ / "p.profile.yaml") << "step_down_edge_margin: {min_drop_leg_fraction: -0.05}\n";
  err = expectThrows([&] { loadUrdf(path); });
  EXPECT_NE(err.find("step_down_edge_margin.min_drop_leg_fraction"), std::string::npos) << err;
}

TEST_F(RobotFiles, MimicJointsAreHeldAndABadLeaderIsNamed) {
  // The small robot's left elbow pitch mimicking its left shoulder pitch: held, one DOF fewer.
  std::string u = test::editJoint(test::smallUrdfText(), "l_elbow_pitch", [](std::string e) {
    return e + "<mimic joint=\"l_shoulder_pitch\" multiplier=\"1\" offset=\"-0.2\"/>";
  });
  const Model ref = loadRobot("small");
  const Model m = loadUrdf(test::writeRobot(dir_, "mimic", u, false));
  EXPECT_EQ(m.nq(), ref.nq() - 1);
  EXPECT_EQ(m.jointIndex("l_elbow_pitch"), -1);
  ASSERT_EQ(m.held_mimic_joints.size(), 1u);
  EXPECT_EQ(m.held_mimic_joints[0], "l_elbow_pitch (mimics l_shoulder_pitch)");
  EXPECT_TRUE(m.hasLegs());
  u = test::editJoint(test::smallUrdfText(), "l_elbow_pitch", [](std::string e) { return e + "<mimic joint=\"ghost\"/>"; });
  const std::string err = expectThrows([&] { loadUrdf(test::writeRobot(dir_, "mimic_bad", u, false)); });
  EXPECT_NE(err.find("joint 'l_elbow_pitch'"), std::string::npos) << err;
  EXPECT_NE(err.find("'ghost'"), std::string::npos) << err;
}

TEST_F(RobotFiles, MasslessRootIsMergedWithItsWeldedChild) {
  // A ROS-style base_link without inertial, welded to the pelvis 0.1 m above it.
  std::string u = test::smallUrdfText();
  const std::size_t first_link = u.find("<link ");
  u.insert(first_link, "<link name=\"base_link\"/>\n  <joint name=\"base_joint\" type=\"fixed\"><parent link=\"base_link\"/>"
                       "<child link=\"pelvis\"/><origin xyz=\"0 0 -0.1\"/></joint>\n  ");
  const Model ref = loadRobot("small");
  const Model m = loadUrdf(test::writeRobot(dir_, "base_link", u));
  EXPECT_EQ(m.bodies[0].name, "pelvis");
  EXPECT_EQ(m.nq(), ref.nq());
  EXPECT_DOUBLE_EQ(m.total_mass_kg, ref.total_mass_kg);
  const int f = m.frameIndex("base_link");
  ASSERT_GE(f, 0);
  EXPECT_NEAR(m.frames[f].X_BF.p.z(), 0.1, 1e-12);
  EXPECT_TRUE(m.hasLegs());
}

TEST(ShippedProfiles, KeepTheRulesTheCodeHadByName) {
  const Model small = loadRobot("small"), adult = loadRobot("adult");
  EXPECT_EQ(small.profile.hand_frames, (std::vector<std::string>{"l_hand", "r_hand"}));
  EXPECT_TRUE(small.profile.wln_direction_rule);
  EXPECT_TRUE(small.profile.landing_drift_correction);
  EXPECT_TRUE(std::isnan(small.profile.heel_lift_min_behind_fraction));
  EXPECT_TRUE(adult.profile.hand_frames.empty());
  EXPECT_FALSE(adult.profile.wln_direction_rule);
  EXPECT_FALSE(adult.profile.landing_drift_correction);
  EXPECT_EQ(adult.profile.heel_lift_min_behind_fraction, 0.5);
  EXPECT_EQ(adult.profile.request.step_time_s, 0.9);
  EXPECT_EQ(small.profile.request.cog_height_m, 0.19);
  // The wider step-down edge margin below the high risers: the adult's only (its landing foot
  // falls short; the small robot's 3 cm steps walk with 5 mm).
  EXPECT_EQ(adult.profile.step_down_margin_min_drop_leg_fraction, 0.05);
  EXPECT_TRUE(std::isnan(small.profile.step_down_margin_min_drop_leg_fraction));
}

TEST(Jvrc1, LoadsUneditedWithLegsFromTheTree) {
  SKIP_WITHOUT_JVRC();
  const Model m = loadUrdf(jvrcUrdf());
  EXPECT_EQ(m.name, "jvrc1");
  EXPECT_EQ(m.bodies[0].name, "PELVIS_S");         // base_link (no inertial) merged with the pelvis
  EXPECT_GE(m.frameIndex("base_link"), 0);
  EXPECT_FALSE(m.held_mimic_joints.empty());
  ASSERT_TRUE(m.hasLegs()) << m.legs_note;
  EXPECT_EQ(roleJoint(m, Side::Left, LegJoint::HipPitch), "L_HIP_P");
  EXPECT_EQ(roleJoint(m, Side::Left, LegJoint::HipRoll), "L_HIP_R");
  EXPECT_EQ(roleJoint(m, Side::Left, LegJoint::HipYaw), "L_HIP_Y");
  EXPECT_EQ(roleJoint(m, Side::Right, LegJoint::KneePitch), "R_KNEE");
  EXPECT_EQ(roleJoint(m, Side::Right, LegJoint::AnklePitch), "R_ANKLE_P");
  EXPECT_EQ(roleJoint(m, Side::Right, LegJoint::AnkleRoll), "R_ANKLE_R");
  EXPECT_TRUE(m.legs[0].sole_derived);
  const RobotFacts f = computeRobotFacts(m);
  EXPECT_EQ(f.dof_per_group[static_cast<int>(JointGroup::Legs)], 12);
  EXPECT_NEAR(f.standing_height_m, 1.6, 0.15);     // JVRC-1 is about 1.6 m tall
  EXPECT_GT(m.leg_length_m, 0.5);
  // Every joint, fingers to knees, has the effort limit 100 N m: reported, the servos use the weight.
  const std::vector<std::string> limits = placeholderLimits(m);
  ASSERT_EQ(limits.size(), 1u);
  EXPECT_NE(limits[0].find("every joint has the effort limit 100 N m"), std::string::npos) << limits[0];
  EXPECT_TRUE(effortLimitsAreUniform(m));
  EXPECT_NEAR(servoEffortNm(m, m.jointIndex("L_KNEE")), m.total_mass_kg * 9.81 * 0.5 * m.leg_length_m, 1e-9);
  EXPECT_FALSE(effortLimitsAreUniform(loadRobot("small")));
  EXPECT_TRUE(walkProblems(m).empty()) << walkProblems(m).front();
}

}  // namespace
