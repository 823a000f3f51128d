// The two robots of Tables 7-1 and 7-2 as loaded from meshes/{small,adult}/*.urdf.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <map>

#include <Eigen/Eigenvalues>

#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/robot_facts.hpp"
#include "walk/model/data_dir.hpp"
#include "walk/model/mesh.hpp"
#include "walk/model/urdf_loader.hpp"

using namespace walk;

namespace {

struct Expected {
  const char* name;
  double height_m, mass_kg;
  int dof;
  std::map<JointGroup, int> groups;
};

const Expected kSmall{"small", 0.43, 1.8, 24,
                      {{JointGroup::Head, 2}, {JointGroup::Arms, 8}, {JointGroup::Hands, 0},
                       {JointGroup::Torso, 2}, {JointGroup::Legs, 12}, {JointGroup::Other, 0}}};
const Expected kAdult{"adult", 1.45, 68.0, 50,
                      {{JointGroup::Head, 0}, {JointGroup::Arms, 12}, {JointGroup::Hands, 24},
                       {JointGroup::Torso, 2}, {JointGroup::Legs, 12}, {JointGroup::Other, 0}}};

// Each robot is loaded once for the whole test program.
const Model& robot(const std::string& name) {
  static const Model small = loadUrdf(robotUrdfPath("small"));
  static const Model adult = loadUrdf(robotUrdfPath("adult"));
  return name == "small" ? small : adult;
}

class Robot : public ::testing::TestWithParam<Expected> {
 protected:
  const Model& m() const { return robot(GetParam().name); }
};

}  // namespace

TEST_P(Robot, MatchesTables7_1And7_2) {
  const Expected& e = GetParam();
  const RobotFacts f = computeRobotFacts(m());
  EXPECT_EQ(f.name, e.name);
  EXPECT_NEAR(f.total_mass_kg, e.mass_kg, 0.02 * e.mass_kg);
  EXPECT_NEAR(f.standing_height_m, e.height_m, 0.03 * e.height_m);
  EXPECT_EQ(f.dof, e.dof);
  EXPECT_EQ(m().nq(), e.dof);
  for (const auto& [group, count] : e.groups)
    EXPECT_EQ(f.dof_per_group[static_cast<int>(group)], count) << jointGroupName(group);
  // The COG stands over the feet, at about half the height.
  EXPECT_LT(std::abs(f.p_FCog.x()), 0.02 * e.height_m);
  EXPECT_LT(std::abs(f.p_FCog.y()), 1e-9);
  EXPECT_GT(f.p_FCog.z(), 0.4 * e.height_m);
  EXPECT_LT(f.p_FCog.z(), 0.6 * e.height_m);
}

TEST_P(Robot, EveryInertiaIsPhysical) {
  for (const Body& b : m().bodies) {
    EXPECT_GE(b.mass_kg, 0.005) << b.name;
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(b.I_Com_B).eigenvalues();
    EXPECT_GT(ev(0), 0.0) << b.name;                       // positive definite
    EXPECT_GE(ev(0) + ev(1), ev(2) * (1.0 - 1e-9)) << b.name;  // triangle inequality
    EXPECT_LT((b.I_Com_B - b.I_Com_B.transpose()).norm(), 1e-15) << b.name;
  }
}

TEST_P(Robot, LegsFollowFig2_4WithTheirAxesInTheZeroPosture) {
  const Model& model = m();
  ASSERT_TRUE(model.hasLegs());
  KinematicsData d(model);
  forwardKinematics(model, Eigen::VectorXd::Zero(model.nq()), Pose::Identity(), d);
  const Eigen::Vector3d expected_axis[6] = {Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX(),
                                            Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitY(),
                                            Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX()};
  const char* names[6] = {"hip_yaw", "hip_roll", "hip_pitch", "knee_pitch", "ankle_pitch", "ankle_roll"};
  for (Side s : {Side::Left, Side::Right}) {
    const Leg& leg = model.legs[index(s)];
    const std::string prefix = s == Side::Left ? "l_" : "r_";
    for (int j = 0; j < 6; ++j) {
      EXPECT_EQ(model.bodies[leg.body[j]].joint_name, prefix + names[j]);
      EXPECT_LT((d.z_W[leg.body[j]] - expected_axis[j]).norm(), 1e-12) << prefix << names[j];
    }
    EXPECT_EQ(leg.foot_body, leg.body[5]);
    EXPECT_EQ(model.subtree_end[leg.foot_body], leg.foot_body + 1) << "the foot is a leaf";
    // The sole is under the ankle, level, and on the correct side.
    const Pose X_WS = framePose(model, d, leg.sole_frame);
    const Eigen::Vector3d p_ankle = d.X_WB[leg.body[5]].p;
    EXPECT_NEAR(X_WS.p.x(), p_ankle.x(), 1e-12);
    EXPECT_NEAR(X_WS.p.y(), p_ankle.y(), 1e-12);
    EXPECT_LT(X_WS.p.z(), p_ankle.z());
    EXPECT_LT((X_WS.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_GT(s == Side::Left ? X_WS.p.y() : -X_WS.p.y(), 0.0);
  }
}

TEST_P(Robot, CrouchIsHipPitchNegativeKneePositiveAnklePitchNegative) {
  const Model& model = m();
  KinematicsData d(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  const double hip = -0.4, knee = 0.8, ankle = -0.4;
  for (const Leg& leg : model.legs) {
    q[Model::qIndex(leg.body[2])] = hip;
    q[Model::qIndex(leg.body[3])] = knee;
    q[Model::qIndex(leg.body[4])] = ankle;
  }
  const Pose X_WS = Pose::Identity();
  forwardKinematicsFixedFoot(model, Eigen::VectorXd::Zero(model.nq()), Side::Left, X_WS, d);
  const double pelvis_z_straight = d.X_WB[0].p.z();
  forwardKinematicsFixedFoot(model, q, Side::Left, X_WS, d);
  // The pelvis goes down and stays upright; the knee moves forward of the sole; the other sole
  // stays level and on the floor.
  EXPECT_LT(d.X_WB[0].p.z(), pelvis_z_straight);
  EXPECT_LT((d.X_WB[0].R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  const Leg& left = model.legs[index(Side::Left)];
  EXPECT_GT(d.X_WB[left.body[3]].p.x(), 0.0) << "the knee moves forward in a crouch";
  const Pose X_WR = framePose(model, d, model.legs[index(Side::Right)].sole_frame);
  EXPECT_NEAR(X_WR.p.z(), 0.0, 1e-12);
  EXPECT_LT((X_WR.R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  // Every leg limit admits this crouch.
  for (const Leg& leg : model.legs)
    for (int j = 2; j <= 4; ++j) {
      const JointLimits& l = model.bodies[leg.body[j]].limits;
      const double v = q[Model::qIndex(leg.body[j])];
      EXPECT_TRUE(v > l.q_min_rad && v < l.q_max_rad) << model.bodies[leg.body[j]].joint_name;
    }
}

TEST_P(Robot, EveryJointHasLimitsAndLeftAndRightMirror) {
  const Model& model = m();
  for (int b = 1; b < static_cast<int>(model.bodies.size()); ++b) {
    const Body& body = model.bodies[b];
    EXPECT_LT(body.limits.q_min_rad, body.limits.q_max_rad) << body.joint_name;
    EXPECT_GT(body.limits.effort_max_Nm, 0.0) << body.joint_name;
    EXPECT_GE(body.limits.velocity_max_rad_s, 5.0) << body.joint_name;
    EXPECT_LE(body.limits.velocity_max_rad_s, 8.0) << body.joint_name;
    if (body.name.rfind("l_", 0) != 0) continue;
    const int r = model.bodyIndex("r_" + body.name.substr(2));
    ASSERT_GE(r, 0) << body.name;
    const Body& mirror = model.bodies[r];
    EXPECT_EQ(mirror.joint_name, "r_" + body.joint_name.substr(2));
    EXPECT_DOUBLE_EQ(mirror.mass_kg, body.mass_kg);
    EXPECT_NEAR(mirror.p_BCom.y(), -body.p_BCom.y(), 1e-12) << body.name;
    EXPECT_NEAR(mirror.X_PJ.p.y(), -body.X_PJ.p.y(), 1e-12) << body.name;
    EXPECT_DOUBLE_EQ(mirror.limits.effort_max_Nm, body.limits.effort_max_Nm);
  }
}

TEST_P(Robot, MeshesAreResolvedAndLoad) {
  const RobotFacts f = computeRobotFacts(m());
  ASSERT_FALSE(f.mesh_files.empty());
  for (const std::string& path : f.mesh_files) {
    EXPECT_TRUE(std::filesystem::path(path).is_absolute()) << path;
    const TriangleMesh mesh = loadTriangleMesh(path);
    EXPECT_GE(mesh.triangleCount(), 12) << path;
    EXPECT_EQ(mesh.indices.size() % 3, 0u);
    EXPECT_GT(mesh.bounds.volume(), 0.0) << path;
  }
  for (const Body& b : m().bodies) {
    EXPECT_FALSE(b.visuals.empty()) << b.name;
    EXPECT_EQ(b.visuals.size(), b.collisions.size()) << b.name;
  }
}

INSTANTIATE_TEST_SUITE_P(Tables7, Robot, ::testing::Values(kSmall, kAdult),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(AdultRobot, TheFixedHeadIsLumpedIntoTheTorso) {
  const Model& m = robot("adult");
  EXPECT_EQ(m.bodyIndex("head"), -1) << "a fixed link is not a body";
  const int torso = m.bodyIndex("torso");
  ASSERT_GE(torso, 0);
  EXPECT_NEAR(m.bodies[torso].mass_kg, 11.88 + 3.0, 1e-9);
  EXPECT_EQ(m.bodies[torso].visuals.size(), 2u) << "the head mesh moves to the torso";
  const int head = m.frameIndex("head");
  ASSERT_GE(head, 0);
  EXPECT_EQ(m.frames[head].body, torso);
  EXPECT_NEAR(m.frames[head].X_BF.p.z(), 0.25, 1e-12);
  // The lumped COM lies between the torso's own (z 0.13) and the head's (above 0.25).
  EXPECT_GT(m.bodies[torso].p_BCom.z(), 0.13);
  EXPECT_LT(m.bodies[torso].p_BCom.z(), 0.25);
}

TEST(SmallRobot, HandsHeadAndImuAreFrames) {
  const Model& m = robot("small");
  for (const char* f : {"l_hand", "r_hand", "imu", "l_sole", "r_sole"}) EXPECT_GE(m.frameIndex(f), 0) << f;
  EXPECT_EQ(m.bodies[m.frames[m.frameIndex("l_hand")].body].name, "l_forearm");
  EXPECT_EQ(m.bodies[0].name, "pelvis");
}

TEST(RobotUrdfPath, PointsIntoTheRepository) {
  EXPECT_EQ(robotUrdfPath("small"), walk::dataDir() + "/meshes/small/small.urdf");
  EXPECT_TRUE(std::filesystem::exists(robotUrdfPath("adult")));
}
