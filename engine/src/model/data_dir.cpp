#include "walk/model/data_dir.hpp"

#include <cstdlib>
#include <filesystem>
#include <system_error>

// Both are defined for this file only (engine/CMakeLists.txt), so no other object file depends on
// where the tree was checked out.
#ifndef WALK_SOURCE_DATA_DIR
#error "WALK_SOURCE_DATA_DIR (the source tree) must be defined for data_dir.cpp"
#endif
#ifndef WALK_INSTALL_DATA_DIR
#error "WALK_INSTALL_DATA_DIR (<install prefix>/share/humanoid_walk) must be defined for data_dir.cpp"
#endif

namespace walk {

namespace fs = std::filesystem;

std::string dataDir() {
  if (const char* env = std::getenv("WALK_DATA_DIR"); env != nullptr && env[0] != '\0') return env;
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const fs::path installed = exe.parent_path().parent_path() / "share" / "humanoid_walk";
    if (fs::is_directory(installed, ec)) return installed.string();
  }
  if (fs::is_directory(WALK_SOURCE_DATA_DIR, ec)) return WALK_SOURCE_DATA_DIR;
  return WALK_INSTALL_DATA_DIR;
}

}  // namespace walk
