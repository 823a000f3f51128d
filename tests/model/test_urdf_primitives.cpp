// URDF primitives as link geometry (issue 15): <box>, <cylinder> and <sphere> collision (and visual)
// geometry load, the sole is placed on the lowest face of the foot's collision geometry whatever
// its kind, and a malformed primitive is one error naming the link and the attribute. Variants of
// the shipped small robot built in the test: its feet's collision meshes (boxes) replaced by a
// <box> of the mesh's bounds, a <cylinder> or a <sphere>, and the sole frames removed.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <string>

#include "robot_variants.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/robot_facts.hpp"
#include "walk/model/data_dir.hpp"
#include "walk/model/mesh.hpp"
#include "walk/model/urdf_loader.hpp"

namespace walk {
namespace {

namespace fs = std::filesystem;

std::string noSoles(std::string u) {
  for (const char* side : {"l", "r"}) {
    u = std::regex_replace(u, std::regex("<joint name=\"" + std::string(side) + "_sole_joint\"[\\s\\S]*?</joint>"), "");
    u = std::regex_replace(u, std::regex("<link name=\"" + std::string(side) + "_sole\"/>"), "");
  }
  return u;
}

// The <collision> of link `link` replaced by `xml`.
std::string setCollision(std::string u, const std::string& link, const std::string& xml) {
  const std::size_t l = u.find("<link name=\"" + link + "\">");
  const std::size_t a = u.find("<collision>", l);
  const std::size_t b = u.find("</collision>", a) + std::string("</collision>").size();
  if (l == std::string::npos || a == std::string::npos) throw std::runtime_error("no collision in link " + link);
  return u.replace(a, b - a, xml);
}

std::string xyz(const Eigen::Vector3d& v) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.9g %.9g %.9g", v.x(), v.y(), v.z());
  return buf;
}

// Both feet's collision geometry replaced by `geometry` (an XML element) at the centre of the
// foot mesh's bounds, plus `offset` there.
std::string withFeet(const std::string& geometry, const Eigen::Vector3d& offset = Eigen::Vector3d::Zero()) {
  std::string u = noSoles(test::smallUrdfText());
  for (const char* side : {"l", "r"}) {
    const TriangleMesh mesh = loadTriangleMesh(dataDir() + "/meshes/small/" + side + "_foot.stl");
    u = setCollision(u, std::string(side) + "_foot",
                     "<collision><origin xyz=\"" + xyz(mesh.bounds.center() + offset) +
                         "\" rpy=\"0 0 0\"/><geometry>" + geometry + "</geometry></collision>");
  }
  return u;
}

class Primitives : public ::testing::Test {
 protected:
  fs::path dir_ = fs::temp_directory_path() / ("walk_primitives_" + std::to_string(::getpid()));
  void TearDown() override { fs::remove_all(dir_); }
  Model load(const std::string& stem, const std::string& urdf) { return loadUrdf(test::writeRobot(dir_, stem, urdf, false)); }
  // The sole frame of side s at q = 0 in the root frame.
  static Pose sole(const Model& m, int s) {
    KinematicsData d(m);
    forwardKinematics(m, Eigen::VectorXd::Zero(m.nq()), Pose::Identity(), d);
    return framePose(m, d, m.legs[s].sole_frame);
  }
  static std::string error(const std::function<void()>& f) {
    try {
      f();
    } catch (const std::exception& e) {
      return e.what();
    }
    return "";
  }
};

TEST_F(Primitives, BoxFeetGiveTheSoleOfTheMeshFeet) {
  const TriangleMesh mesh = loadTriangleMesh(dataDir() + "/meshes/small/l_foot.stl");
  const Model ref = load("small_mesh_feet", noSoles(test::smallUrdfText()));
  const Model m = load("small_box_feet", withFeet("<box size=\"" + xyz(mesh.bounds.sizes()) + "\"/>"));
  ASSERT_TRUE(m.hasLegs()) << m.legs_note;
  for (int s = 0; s < 2; ++s) {
    ASSERT_EQ(m.bodies[m.legs[s].foot_body].collisions.size(), 1u);
    EXPECT_EQ(m.bodies[m.legs[s].foot_body].collisions[0].mesh_path.rfind("primitive:box ", 0), 0u);
    EXPECT_TRUE(m.legs[s].sole_derived);
    EXPECT_LT((sole(m, s).p - sole(ref, s).p).norm(), 1e-9) << "side " << s;
  }
  const std::vector<std::string> problems = walkProblems(m);
  EXPECT_TRUE(problems.empty()) << problems.front();
}

TEST_F(Primitives, CylinderFootSoleIsTheCentreOfItsBottomDisk) {
  const double length = 0.01;
  const Model m = load("small_cylinder_feet", withFeet("<cylinder radius=\"0.02\" length=\"0.01\"/>"));
  ASSERT_TRUE(m.hasLegs()) << m.legs_note;
  for (int s = 0; s < 2; ++s) {
    KinematicsData d(m);
    forwardKinematics(m, Eigen::VectorXd::Zero(m.nq()), Pose::Identity(), d);
    const Geometry& g = m.bodies[m.legs[s].foot_body].collisions.at(0);
    EXPECT_EQ(g.mesh_path, primitiveMeshSource("cylinder", {0.02, length}));
    const Eigen::Vector3d c = d.X_WB[m.legs[s].foot_body] * g.X_BG.p;
    const Pose X = sole(m, s);
    EXPECT_NEAR(X.p.z(), c.z() - 0.5 * length, 1e-9);
    EXPECT_NEAR(X.p.x(), c.x(), 1e-9);
    EXPECT_NEAR(X.p.y(), c.y(), 1e-9);
  }
}

TEST_F(Primitives, SphereFootSoleIsItsLowestPoint) {
  const Model m = load("small_sphere_feet", withFeet("<sphere radius=\"0.015\"/>"));
  ASSERT_TRUE(m.hasLegs()) << m.legs_note;
  for (int s = 0; s < 2; ++s) {
    KinematicsData d(m);
    forwardKinematics(m, Eigen::VectorXd::Zero(m.nq()), Pose::Identity(), d);
    const Geometry& g = m.bodies[m.legs[s].foot_body].collisions.at(0);
    EXPECT_EQ(g.mesh_path, primitiveMeshSource("sphere", {0.015}));
    const Eigen::Vector3d c = d.X_WB[m.legs[s].foot_body] * g.X_BG.p;
    const Pose X = sole(m, s);
    EXPECT_NEAR(X.p.z(), c.z() - 0.015, 1e-9);
    EXPECT_NEAR(X.p.x(), c.x(), 1e-9);
    EXPECT_NEAR(X.p.y(), c.y(), 1e-9);
  }
}

TEST_F(Primitives, TessellationsAreExactWhereTheSoleIsTaken) {
  const TriangleMesh b = loadTriangleMesh(primitiveMeshSource("box", {0.1, 0.06, 0.02}));
  EXPECT_EQ(b.triangleCount(), 12);
  EXPECT_LT((b.bounds.min() - Eigen::Vector3d(-0.05, -0.03, -0.01)).norm(), 1e-15);
  EXPECT_LT((b.bounds.max() - Eigen::Vector3d(0.05, 0.03, 0.01)).norm(), 1e-15);
  const TriangleMesh c = loadTriangleMesh(primitiveMeshSource("cylinder", {0.02, 0.1}));
  EXPECT_EQ(c.triangleCount(), 4 * kCylinderSides);
  EXPECT_NEAR(c.bounds.min().z(), -0.05, 1e-15);
  EXPECT_NEAR(c.bounds.max().x(), 0.02, 1e-15);
  const TriangleMesh s = loadTriangleMesh(primitiveMeshSource("sphere", {0.03}));
  EXPECT_NEAR(s.bounds.min().z(), -0.03, 1e-15);
  for (const Eigen::Vector3d& v : s.vertices) EXPECT_NEAR(v.norm(), 0.03, 1e-12);
  EXPECT_THROW(loadTriangleMesh("primitive:cone 0.1"), ModelError);
  EXPECT_THROW(loadTriangleMesh("primitive:box 0.1 0 0.1"), ModelError);
}

TEST_F(Primitives, MalformedPrimitivesAreNamed) {
  const std::string bad_box = error([&] { load("bad_box", withFeet("<box size=\"0.1 0.05\"/>")); });
  EXPECT_NE(bad_box.find("link 'l_foot'"), std::string::npos) << bad_box;
  EXPECT_NE(bad_box.find("size='0.1 0.05' must be three positive numbers"), std::string::npos) << bad_box;
  const std::string bad_sphere = error([&] { load("bad_sphere", withFeet("<sphere radius=\"-0.01\"/>")); });
  EXPECT_NE(bad_sphere.find("radius='-0.01' must be a positive number"), std::string::npos) << bad_sphere;
  const std::string no_length = error([&] { load("bad_cylinder", withFeet("<cylinder radius=\"0.01\"/>")); });
  EXPECT_NE(no_length.find("<cylinder> at line"), std::string::npos) << no_length;
  EXPECT_NE(no_length.find("lacks 'length'"), std::string::npos) << no_length;
  const std::string capsule = error([&] { load("bad_capsule", withFeet("<capsule radius=\"0.01\" length=\"0.02\"/>")); });
  EXPECT_NE(capsule.find("<capsule> geometry"), std::string::npos) << capsule;
  EXPECT_NE(capsule.find("not supported"), std::string::npos) << capsule;
}

}  // namespace
}  // namespace walk

namespace walk {
namespace {

// Continuous joints (issue 15): unbounded revolute joints, <limit> optional.
TEST(ContinuousJoints, LoadAsUnboundedRevoluteJoints) {
  const fs::path dir = fs::temp_directory_path() / ("walk_continuous_" + std::to_string(::getpid()));
  const Model ref = loadRobot("small");
  const Model m = loadUrdf(test::writeRobot(dir, "small_continuous", test::continuousSmallUrdf()));
  ASSERT_TRUE(m.hasLegs()) << m.legs_note;
  EXPECT_EQ(m.nq(), ref.nq());
  const JointLimits& neck = m.bodies[m.jointIndex("neck_yaw")].limits;
  EXPECT_TRUE(std::isinf(neck.q_min_rad) && neck.q_min_rad < 0);
  EXPECT_TRUE(std::isinf(neck.q_max_rad) && neck.q_max_rad > 0);
  EXPECT_EQ(neck.effort_max_Nm, ref.bodies[ref.jointIndex("neck_yaw")].limits.effort_max_Nm);
  const JointLimits& elbow = m.bodies[m.jointIndex("l_elbow_yaw")].limits;
  const JointLimits& elbow_ref = ref.bodies[ref.jointIndex("l_elbow_yaw")].limits;
  EXPECT_TRUE(std::isinf(elbow.q_max_rad));
  EXPECT_EQ(elbow.effort_max_Nm, elbow_ref.effort_max_Nm);
  EXPECT_EQ(elbow.velocity_max_rad_s, elbow_ref.velocity_max_rad_s);
  // Without <limit>: one error naming the joint (effort and velocity are needed).
  try {
    loadUrdf(test::writeRobot(dir, "small_continuous_no_limit", test::continuousSmallUrdf(false)));
    ADD_FAILURE() << "a continuous joint without <limit> loaded";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'neck_yaw': continuous, but no <limit effort=... velocity=...>"),
              std::string::npos)
        << e.what();
  }
  // A bad number in a continuous joint's <limit> is still named.
  std::string bad = test::editJoint(test::continuousSmallUrdf(), "l_elbow_yaw", [](std::string e) {
    return std::regex_replace(e, std::regex("effort=\"[^\"]*\""), "effort=\"strong\"");
  });
  try {
    loadUrdf(test::writeRobot(dir, "small_bad_continuous", bad));
    ADD_FAILURE() << "a continuous joint with effort='strong' loaded";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'l_elbow_yaw': <limit effort>: 'strong' is not a finite number"),
              std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace walk
