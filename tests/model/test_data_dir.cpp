// walk::dataDir(): $WALK_DATA_DIR overrides, else (in the build tree) the source tree. The
// installed case (<prefix>/share/humanoid_walk next to the executable) is checked by the install
// test (tests/install/install_test.sh), which runs a walk-server from a temporary prefix.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>

#include "walk/model/data_dir.hpp"
#include "walk/model/urdf_loader.hpp"

namespace {

// Sets or unsets WALK_DATA_DIR for one test and restores the caller's value.
class DataDirEnv {
 public:
  explicit DataDirEnv(const char* value) {
    if (const char* old = std::getenv("WALK_DATA_DIR")) old_ = std::string(old);
    if (value) setenv("WALK_DATA_DIR", value, 1);
    else unsetenv("WALK_DATA_DIR");
  }
  ~DataDirEnv() {
    if (old_) setenv("WALK_DATA_DIR", old_->c_str(), 1);
    else unsetenv("WALK_DATA_DIR");
  }

 private:
  std::optional<std::string> old_;
};

TEST(DataDir, BuildTreeUsesTheSourceTree) {
  DataDirEnv env(nullptr);
  EXPECT_EQ(std::filesystem::path(walk::dataDir()), std::filesystem::path(WALK_SOURCE_DIR));
  EXPECT_TRUE(std::filesystem::is_regular_file(walk::robotUrdfPath("small"))) << walk::robotUrdfPath("small");
}

TEST(DataDir, EnvironmentOverrides) {
  DataDirEnv env("/opt/elsewhere/share/humanoid_walk");
  EXPECT_EQ(walk::dataDir(), "/opt/elsewhere/share/humanoid_walk");
  EXPECT_EQ(walk::robotUrdfPath("small"), "/opt/elsewhere/share/humanoid_walk/meshes/small/small.urdf");
}

TEST(DataDir, EmptyEnvironmentIsIgnored) {
  DataDirEnv env("");
  EXPECT_EQ(std::filesystem::path(walk::dataDir()), std::filesystem::path(WALK_SOURCE_DIR));
}

}  // namespace
