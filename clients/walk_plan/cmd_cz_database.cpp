// walk-plan cz-database: builds the optimised-COG-height database (cz_database.hpp) over a grid
// of step length x step height x step time for each robot, and writes it as JSON.
//
//   walk-plan cz-database --out scenarios/cz_database/ [--robot small --robot adult]
//
// Writes OUT/cz_database.json. The grids (below) are coarse so that the build stays within a few
// minutes on two cores; every grid point runs the constant scan and the optimisation.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>
#include <stdexcept>

#include "command_registry.hpp"
#include "walk/cog_opt/cz_database_build.hpp"
#include "walk/kinematics/forward_kinematics.hpp"
#include "walk/kinematics/robot_facts.hpp"
#include "walk/model/urdf_loader.hpp"

namespace {

// Grid of a robot: step length [m], step (swing) height [m], step time [s], from its profile
// (cz_grid; the adult's contains Table 5-1's walk, 0.1 m, 0.03 m, 2.0 s), else around the walk
// defaults derived from the leg (0.5, 1, 1.5 x step length; 0.5, 1 x swing height; 1.2, 1.8,
// 2.4 x step time).
std::array<std::vector<double>, walk::cog_opt::kCzAxes> gridOf(const walk::Model& model) {
  const walk::RobotProfile& p = model.profile;
  if (!p.cz_grid_step_length_m.empty()) return {p.cz_grid_step_length_m, p.cz_grid_step_height_m, p.cz_grid_step_time_s};
  walk::KinematicsData kin(model);
  walk::forwardKinematics(model, Eigen::VectorXd::Zero(model.nq()), walk::Pose::Identity(), kin);
  const double cog_m = kin.p_WCog.z() - kin.X_WF[static_cast<std::size_t>(model.legs[0].sole_frame)].p.z();
  const walk::DerivedWalkDefaults d = walk::derivedWalkDefaults(model.leg_length_m, cog_m);
  return {std::vector<double>{0.5 * d.step_length_m, d.step_length_m, 1.5 * d.step_length_m},
          std::vector<double>{0.5 * d.swing_height_m, d.swing_height_m},
          std::vector<double>{1.2 * d.step_time_s, 1.8 * d.step_time_s, 2.4 * d.step_time_s}};
}

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand("cz-database", "build the database of optimised COG-height profiles (chapter 5, section 5.5)");
  static std::string out_dir;
  static std::vector<std::string> robots;
  sub->add_option("--out", out_dir, "output directory (cz_database.json is written there)")->required();
  sub->add_option("--robot", robots, "robots to build: shipped names or URDF paths (default: small and adult)");
  sub->callback([] {
    std::vector<std::string> names = robots.empty() ? std::vector<std::string>{"small", "adult"} : robots;
    walk::cog_opt::CzDatabase db;
    for (const std::string& robot : names) {
      const walk::Model model = walk::loadRobot(robot);
      if (!model.hasLegs()) throw std::invalid_argument("--robot '" + robot + "': no legs found: " + model.legs_note);
      // Plans name the robot by the URDF's <robot name> (the limits' robot).
      const std::string name = walk::isUrdfPath(robot) ? model.name : robot;
      const auto t0 = std::chrono::steady_clock::now();
      db.robots.push_back(walk::cog_opt::buildCzDatabaseRobot(model, name, gridOf(model), 0.2, [](int i, int n, const std::string& msg) {
        std::printf("[%d/%d] %s\n", i, n, msg.c_str());
        std::fflush(stdout);
      }));
      std::printf("robot '%s': %zu grid points in %.1f s\n", name.c_str(), db.robots.back().entries.size(),
                  std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    }
    std::filesystem::create_directories(out_dir);
    const std::string path = (std::filesystem::path(out_dir) / "cz_database.json").string();
    walk::cog_opt::saveCzDatabase(db, path);
    std::printf("wrote %s\n", path.c_str());
  });
}

walk::plan::CommandRegistration reg("cz-database", setup);

}  // namespace
