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
#include "walk/model/urdf_loader.hpp"

namespace {

// Grid per robot: step length [m], step (swing) height [m], step time [s]. The adult's contains
// Table 5-1's walk (0.1 m, 0.03 m, 2.0 s).
const std::map<std::string, std::array<std::vector<double>, walk::cog_opt::kCzAxes>>& grids() {
  static const std::map<std::string, std::array<std::vector<double>, walk::cog_opt::kCzAxes>> g{
      {"adult", {{{0.05, 0.10, 0.15}, {0.02, 0.04}, {1.5, 2.0, 2.5}}}},
      {"small", {{{0.02, 0.04, 0.06}, {0.01, 0.02}, {0.6, 0.9, 1.2}}}},
  };
  return g;
}

void setup(CLI::App& app) {
  auto* sub = app.add_subcommand("cz-database", "build the database of optimised COG-height profiles (chapter 5, section 5.5)");
  static std::string out_dir;
  static std::vector<std::string> robots;
  sub->add_option("--out", out_dir, "output directory (cz_database.json is written there)")->required();
  sub->add_option("--robot", robots, "robots to build (default: small and adult)");
  sub->callback([] {
    std::vector<std::string> names = robots.empty() ? std::vector<std::string>{"small", "adult"} : robots;
    walk::cog_opt::CzDatabase db;
    for (const std::string& name : names) {
      const auto it = grids().find(name);
      if (it == grids().end()) throw std::invalid_argument("--robot: no grid for robot '" + name + "' (known: small, adult)");
      const walk::Model model = walk::loadUrdf(walk::robotUrdfPath(name));
      const auto t0 = std::chrono::steady_clock::now();
      db.robots.push_back(walk::cog_opt::buildCzDatabaseRobot(model, name, it->second, 0.2, [](int i, int n, const std::string& msg) {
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
