// The walk-model command-line tool on both robots (JSON) and on a bad file.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "walk/model/urdf_loader.hpp"

namespace fs = std::filesystem;

namespace {

struct ToolRun {
  int exit_code = -1;
  std::string out, err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Shell-quoted (single quotes; the paths here hold none).
std::string sh(const std::string& s) {
  std::string out = "'";
  out += s;
  out += "'";
  return out;
}

ToolRun runWalkModel(const std::string& args) {
  const std::string tool = WALK_BINARY_DIR "/clients/walk_model/walk-model";
  EXPECT_TRUE(fs::exists(tool)) << tool << " is not built";
  const fs::path dir = fs::temp_directory_path() / ("walk_model_tool_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string cmd = sh(tool) + " " + args + " > " + sh((dir / "out").string()) + " 2> " + sh((dir / "err").string());
  const int status = std::system(cmd.c_str());
  ToolRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(dir / "out");
  r.err = slurp(dir / "err");
  fs::remove_all(dir);
  return r;
}

void checkRobot(const std::string& name, double mass_kg, double height_m, int dof,
                const std::map<std::string, int>& groups) {
  const ToolRun r = runWalkModel(sh(walk::robotUrdfPath(name)) + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j.at("name"), name);
  EXPECT_EQ(j.at("dof").get<int>(), dof);
  EXPECT_NEAR(j.at("total_mass_kg").get<double>(), mass_kg, 0.02 * mass_kg);
  EXPECT_NEAR(j.at("standing_height_m").get<double>(), height_m, 0.03 * height_m);
  for (const auto& [group, count] : groups) EXPECT_EQ(j.at("dof_groups").at(group).get<int>(), count) << group;
  ASSERT_EQ(j.at("joints").size(), static_cast<size_t>(dof));
  for (const auto& joint : j.at("joints")) {
    EXPECT_LT(joint.at("lower_rad").get<double>(), joint.at("upper_rad").get<double>()) << joint.at("name");
    EXPECT_GT(joint.at("effort_Nm").get<double>(), 0.0);
    EXPECT_GT(joint.at("velocity_rad_s").get<double>(), 0.0);
  }
  EXPECT_EQ(j.at("joints").at(3).at("name"), "l_knee_pitch");
  EXPECT_EQ(j.at("cog_zero_posture_m").size(), 3u);
  EXPECT_GT(j.at("meshes").size(), 20u);
  for (const auto& m : j.at("meshes")) EXPECT_TRUE(fs::exists(m.get<std::string>())) << m;
}

}  // namespace

TEST(WalkModelTool, SmallRobotJson) {
  checkRobot("small", 1.8, 0.43, 24, {{"head", 2}, {"arms", 8}, {"hands", 0}, {"torso", 2}, {"legs", 12}});
}

TEST(WalkModelTool, AdultRobotJson) {
  checkRobot("adult", 68.0, 1.45, 50, {{"head", 0}, {"arms", 12}, {"hands", 24}, {"torso", 2}, {"legs", 12}});
}

TEST(WalkModelTool, TextOutputNamesTheNumbers) {
  const ToolRun r = runWalkModel(sh(walk::robotUrdfPath("small")));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const char* s : {"robot            small", "DOF              24", "total mass       1.800 kg",
                        "standing height  0.43", "l_ankle_roll", "meshes (", "pelvis.stl"})
    EXPECT_NE(r.out.find(s), std::string::npos) << s << "\n" << r.out;
}

TEST(WalkModelTool, BadFileExitsOneWithTheError) {
  const fs::path bad = fs::temp_directory_path() / ("walk_model_bad_" + std::to_string(::getpid()) + ".urdf");
  std::ofstream(bad) << "<robot name=\"b\"><link name=\"a\"><inertial><mass value=\"1\"/>"
                        "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
                        "<link name=\"b\"><inertial><mass value=\"1\"/>"
                        "<inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"/></inertial></link>"
                        "<joint name=\"l_knee_pitch\" type=\"revolute\"><parent link=\"a\"/><child link=\"b\"/>"
                        "</joint></robot>";
  const ToolRun r = runWalkModel(sh(bad.string()) + " --json");
  fs::remove(bad);
  EXPECT_EQ(r.exit_code, 1);
  EXPECT_TRUE(r.out.empty()) << r.out;
  EXPECT_EQ(r.err, "walk-model: " + bad.string() + ": joint 'l_knee_pitch': missing <limit>\n");
}
