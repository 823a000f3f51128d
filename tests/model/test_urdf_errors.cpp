// The URDF loader on small hand-written files: good ones (relative meshes, OBJ, lumping of fixed
// links) and bad ones, each of which must throw a ModelError that names the element.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <random>
#include <sstream>

#include <Eigen/Geometry>
#include <unistd.h>

#include "walk/model/data_dir.hpp"
#include "walk/model/mesh.hpp"
#include "walk/model/urdf_loader.hpp"

using namespace walk;
namespace fs = std::filesystem;

namespace {

// A fresh folder per test under the system temp dir.
class UrdfFiles : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("walk_urdf_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& name, const std::string& text) const {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }

  // Loading `xml` must fail with a ModelError whose message contains every piece of `parts`.
  void expectError(const std::string& xml, std::initializer_list<std::string> parts) const {
    const std::string path = write("robot.urdf", xml);
    try {
      loadUrdf(path);
      ADD_FAILURE() << "accepted:\n" << xml;
    } catch (const ModelError& e) {
      for (const std::string& p : parts) EXPECT_NE(std::string(e.what()).find(p), std::string::npos) << e.what();
    }
  }

  fs::path dir_;
};

std::string inertial(double mass_kg) {
  std::ostringstream s;
  s << "<inertial><origin xyz=\"0 0 0.01\"/><mass value=\"" << mass_kg
    << "\"/><inertia ixx=\"0.002\" ixy=\"0\" ixz=\"0\" iyy=\"0.003\" iyz=\"0\" izz=\"0.004\"/></inertial>";
  return s.str();
}

std::string mesh(const std::string& filename) {
  return "<visual><geometry><mesh filename=\"" + filename + "\"/></geometry></visual>";
}

// A valid two-body URDF; the tests break one thing at a time.
std::string goodUrdf() {
  return "<robot name=\"t\">\n"
         "  <link name=\"base\">" + inertial(1.0) + mesh("package://walk/meshes/small/pelvis.stl") + "</link>\n"
         "  <link name=\"arm\">" + inertial(0.5) + "</link>\n"
         "  <link name=\"tip\"/>\n"
         "  <joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"arm\"/>"
         "<origin xyz=\"0 0 0.1\"/><axis xyz=\"0 1 0\"/>"
         "<limit lower=\"-1\" upper=\"1\" effort=\"2\" velocity=\"3\"/></joint>\n"
         "  <joint name=\"tip_joint\" type=\"fixed\"><parent link=\"arm\"/><child link=\"tip\"/>"
         "<origin xyz=\"0 0 0.2\"/></joint>\n"
         "</robot>\n";
}

std::string replaced(std::string s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return at == std::string::npos ? s : s.replace(at, from.size(), to);
}

const std::string kLimit = "<limit lower=\"-1\" upper=\"1\" effort=\"2\" velocity=\"3\"/>";

}  // namespace

TEST_F(UrdfFiles, TheBaseFileLoads) {
  const Model m = loadUrdf(write("robot.urdf", goodUrdf()));
  ASSERT_EQ(m.nq(), 1);
  EXPECT_EQ(m.bodies[1].joint_name, "j1");
  EXPECT_EQ(m.frames.at(m.frameIndex("tip")).body, 1);
  EXPECT_DOUBLE_EQ(m.total_mass_kg, 1.5);
  EXPECT_DOUBLE_EQ(m.bodies[1].limits.velocity_max_rad_s, 3.0);
  EXPECT_EQ(m.bodies[0].visuals.at(0).mesh_path, walk::dataDir() + "/meshes/small/pelvis.stl");
}

TEST_F(UrdfFiles, MissingLimitNamesTheJoint) {
  expectError(replaced(goodUrdf(), kLimit, ""), {"joint 'j1'", "missing <limit>"});
  expectError(replaced(goodUrdf(), "effort=\"2\" ", ""), {"joint 'j1'", "<limit> lacks 'effort'"});
  expectError(replaced(goodUrdf(), "upper=\"1\"", "upper=\"one\""), {"joint 'j1'", "upper", "'one'"});
  expectError(replaced(goodUrdf(), "upper=\"1\"", "upper=\"-2\""), {"joint 'j1'", "lower limit"});
}

TEST_F(UrdfFiles, UnknownMeshNamesTheLinkAndTheResolvedPath) {
  expectError(replaced(goodUrdf(), "package://walk/meshes/small/pelvis.stl", "nope.stl"),
              {"link 'base': mesh 'nope.stl' not found (resolved to " + (dir_ / "nope.stl").string() + ")"});
  expectError(replaced(goodUrdf(), "package://walk/", "package://other/"), {"link 'base'", "unknown package 'other'"});
  write("broken.stl", "this is not a mesh");
  expectError(replaced(goodUrdf(), "package://walk/meshes/small/pelvis.stl", "broken.stl"),
              {"link 'base': mesh 'broken.stl'", "cannot be used"});
  // URDF primitives load (tests/model/test_urdf_primitives.cpp); another element is named.
  expectError(replaced(goodUrdf(), "<mesh filename=\"package://walk/meshes/small/pelvis.stl\"/>",
                       "<capsule radius=\"1\" length=\"1\"/>"),
              {"link 'base'", "<capsule>", "not supported (<mesh>, <box>, <cylinder> or <sphere>)"});
}

TEST_F(UrdfFiles, NonPositiveMassNamesTheLink) {
  expectError(replaced(goodUrdf(), inertial(0.5), inertial(0.0)), {"link 'arm'", "mass must be positive"});
  expectError(replaced(goodUrdf(), inertial(0.5), inertial(-0.5)), {"link 'arm'", "mass must be positive"});
  expectError(replaced(goodUrdf(), inertial(0.5), ""), {"link 'arm'", "no <inertial>", "'j1'", "mass must be positive"});
  expectError(replaced(goodUrdf(), inertial(1.0), ""), {"link 'base'", "mass must be positive", "root"});
  expectError(replaced(goodUrdf(), "iyy=\"0.003\"", "iyy=\"0.0001\""), {"link 'base'", "triangle inequality"});
  expectError(replaced(goodUrdf(), "ixy=\"0\"", "ixy=\"0.01\""), {"link 'base'", "not positive definite"});
}

TEST_F(UrdfFiles, LoopsAndTwoParentsNameTheLink) {
  const std::string second_parent =
      "<joint name=\"j2\" type=\"fixed\"><parent link=\"base\"/><child link=\"tip\"/></joint>\n</robot>";
  expectError(replaced(goodUrdf(), "</robot>", second_parent), {"link 'tip'", "two parents", "'tip_joint'", "'j2'"});
  // tip -> base closes the loop base -> arm -> tip -> base: no link is left without a parent.
  const std::string loop =
      "<joint name=\"back\" type=\"fixed\"><parent link=\"tip\"/><child link=\"base\"/></joint>\n</robot>";
  expectError(replaced(goodUrdf(), "</robot>", loop), {"loop", "'base'", "'arm'", "'tip'"});
  // A loop beside the tree: x <-> y, both unreachable from the root.
  const std::string island = "<link name=\"x\"/><link name=\"y\"/>"
                             "<joint name=\"xy\" type=\"fixed\"><parent link=\"x\"/><child link=\"y\"/></joint>"
                             "<joint name=\"yx\" type=\"fixed\"><parent link=\"y\"/><child link=\"x\"/></joint></robot>";
  expectError(replaced(goodUrdf(), "</robot>", island), {"link 'x'", "not reachable from the root 'base'", "loop"});
  expectError(replaced(goodUrdf(), "</robot>", "<link name=\"lost\"/></robot>"), {"link 'lost'", "no parent"});
  expectError(replaced(goodUrdf(), "<child link=\"arm\"/>", "<child link=\"base\"/>"), {"joint 'j1'", "own parent"});
  expectError(replaced(goodUrdf(), "<child link=\"arm\"/>", "<child link=\"ghost\"/>"),
              {"joint 'j1'", "child link 'ghost' is not defined"});
  expectError(replaced(goodUrdf(), "<link name=\"tip\"/>", "<link name=\"tip\"/><link name=\"tip\"/>"),
              {"link 'tip'", "defined twice"});
}

TEST_F(UrdfFiles, GarbageEmptyAndNonUrdfFilesAreRejected) {
  expectError("", {"not a URDF", "empty"});
  expectError("   \n\t ", {"not a URDF", "empty"});
  expectError("garbage \x01\x02 <<< >>>", {"not a URDF", "no XML element"});
  expectError("<robot name=\"t\">\n  <link name=\"a\">\n</robot>", {"not a URDF", "XML error at line"});
  expectError("<html><body/></html>", {"not a URDF", "<html>"});
  expectError("<robot name=\"t\"/>", {"robot 't'", "no <link>"});
  // Continuous joints load (unbounded, test_urdf_primitives.cpp), prismatic ones do not.
  expectError(replaced(goodUrdf(), "type=\"revolute\"", "type=\"prismatic\""), {"joint 'j1'", "prismatic", "not supported"});
  expectError(replaced(goodUrdf(), "type=\"revolute\"", "type=\"hinge\""), {"joint 'j1'", "unknown type 'hinge'"});
  expectError(replaced(goodUrdf(), "<axis xyz=\"0 1 0\"/>", "<axis xyz=\"0 0 0\"/>"), {"joint 'j1'", "not a direction"});
  // urdfdom's own complaint (a malformed origin) reaches the message, naming the joint.
  expectError(replaced(goodUrdf(), "<origin xyz=\"0 0 0.1\"/>", "<origin xyz=\"a b c\"/>"), {"urdfdom", "j1"});
  expectError(replaced(goodUrdf(), "<origin xyz=\"0 0 0.1\"/>", "<origin xyz=\"0 0 0.1\" rpy=\"nan 0 0\"/>"),
              {"j1"});
  try {
    loadUrdf((dir_ / "missing.urdf").string());
    ADD_FAILURE() << "loaded a missing file";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.urdf"), std::string::npos) << e.what();
  }
}

TEST_F(UrdfFiles, RelativeObjMeshesLoad) {
  // A tetrahedron with its top at z = 0.3.
  write("tet.obj", "v 0 0 0\nv 0.1 0 0\nv 0 0.1 0\nv 0 0 0.3\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n");
  const Model m = loadUrdf(write("robot.urdf", replaced(goodUrdf(), "package://walk/meshes/small/pelvis.stl", "tet.obj")));
  const std::string path = m.bodies[0].visuals.at(0).mesh_path;
  EXPECT_EQ(path, (dir_ / "tet.obj").string());
  const TriangleMesh tet = loadTriangleMesh(path);
  EXPECT_EQ(tet.triangleCount(), 4);
  EXPECT_NEAR(tet.bounds.max().z(), 0.3, 1e-6);
  EXPECT_NEAR(tet.bounds.min().x(), 0.0, 1e-6);
}

TEST_F(UrdfFiles, MassiveFixedChildIsLumpedWithTheParallelAxisTheorem) {
  // base carries, on a fixed joint at p_BJ rotated by Rz(pi/2), a weight whose inertial frame is
  // offset and rotated by Rx(0.3).
  const std::string weight =
      "<link name=\"weight\"><inertial><origin xyz=\"0.05 0 0\" rpy=\"0.3 0 0\"/><mass value=\"1.5\"/>"
      "<inertia ixx=\"0.01\" ixy=\"0\" ixz=\"0\" iyy=\"0.02\" iyz=\"0\" izz=\"0.025\"/></inertial></link>"
      "<joint name=\"wj\" type=\"fixed\"><parent link=\"base\"/><child link=\"weight\"/>"
      "<origin xyz=\"0.1 0.2 0.3\" rpy=\"0 0 1.5707963267948966\"/></joint></robot>";
  const Model m = loadUrdf(write("robot.urdf", replaced(goodUrdf(), "</robot>", weight)));
  ASSERT_EQ(m.nq(), 1);
  EXPECT_GE(m.frameIndex("weight"), 0);
  // Expected, computed about the composite COM directly.
  const double m0 = 1.0, m1 = 1.5;
  const Eigen::Vector3d c0(0, 0, 0.01);
  const Eigen::Matrix3d R_BJ = Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Matrix3d R_BI = R_BJ * Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Vector3d c1 = Eigen::Vector3d(0.1, 0.2, 0.3) + R_BJ * Eigen::Vector3d(0.05, 0, 0);
  const Eigen::Vector3d c = (m0 * c0 + m1 * c1) / (m0 + m1);
  const Eigen::Matrix3d I0 = Eigen::Vector3d(0.002, 0.003, 0.004).asDiagonal();
  const Eigen::Matrix3d I1 = R_BI * Eigen::Vector3d(0.01, 0.02, 0.025).asDiagonal().toDenseMatrix() * R_BI.transpose();
  Eigen::Matrix3d I = Eigen::Matrix3d::Zero();
  for (const auto& [mi, ci, Ii] : {std::tuple{m0, c0, I0}, std::tuple{m1, c1, I1}}) {
    const Eigen::Vector3d d = ci - c;
    I += Ii + mi * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
  }
  const Body& base = m.bodies[0];
  EXPECT_DOUBLE_EQ(base.mass_kg, m0 + m1);
  EXPECT_LT((base.p_BCom - c).norm(), 1e-12);
  EXPECT_LT((base.I_Com_B - I).norm(), 1e-12) << base.I_Com_B << "\n--\n" << I;
}

TEST_F(UrdfFiles, MutatedRobotFilesNeverCrash) {
  std::ifstream in(robotUrdfPath("small"));
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string original = buffer.str();
  ASSERT_GT(original.size(), 1000u);
  std::mt19937 rng(12345);
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  const std::string noise = "<>/\"= x0-.e";
  int loaded = 0, rejected = 0;
  for (int trial = 0; trial < 150; ++trial) {
    std::string s = original;
    switch (trial % 4) {
      case 0: s.resize(pick(s.size())); break;                                  // truncated
      case 1: s.erase(pick(s.size()), 1 + pick(40)); break;                     // a piece cut out
      case 2: for (int k = 0; k < 3; ++k) s[pick(s.size())] = noise[pick(noise.size())]; break;  // typos
      default: { const size_t at = pick(s.size()); s.insert(pick(s.size()), s.substr(at, 1 + pick(200))); }  // pasted twice
    }
    try {
      loadUrdfString(s, dir_.string());
      ++loaded;
    } catch (const ModelError& e) {
      EXPECT_GT(std::string(e.what()).size(), 10u);
      ++rejected;
    }
  }
  EXPECT_EQ(loaded + rejected, 150);
  EXPECT_GT(rejected, 50);
}
