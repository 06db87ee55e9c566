#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "hybridnav/world/data_files.hpp"
#include "hybridnav/world/scene_io.hpp"
#include "loader_fixtures.hpp"

using namespace hybridnav::world;
using hybridnav::test::TempDir;

namespace {

/// Sets HYBRIDNAV_DATA_DIR for one test and restores what was there.
class DataDirEnv {
 public:
  explicit DataDirEnv(const std::filesystem::path& dir) {
    if (const char* old = std::getenv("HYBRIDNAV_DATA_DIR")) old_ = old;
    ::setenv("HYBRIDNAV_DATA_DIR", dir.c_str(), 1);
  }
  ~DataDirEnv() {
    if (old_.empty())
      ::unsetenv("HYBRIDNAV_DATA_DIR");
    else
      ::setenv("HYBRIDNAV_DATA_DIR", old_.c_str(), 1);
  }

 private:
  std::string old_;
};

}  // namespace

TEST(DataFiles, TheEnvironmentsFolderComesFirstWithOrWithoutTheDataPrefix) {
  TempDir dir;
  const auto scene = dir.write("scenes/tiny.yaml", "x");
  DataDirEnv env(dir.path());
  ASSERT_FALSE(dataDirs().empty());
  EXPECT_EQ(dataDirs().front(), dir.path());
  EXPECT_EQ(findDataFile("scenes/tiny.yaml"), scene);
  EXPECT_EQ(findDataFile("data/scenes/tiny.yaml"), scene);
  // Missing files and absolute paths come back unchanged, so that opening them names them.
  EXPECT_EQ(findDataFile("scenes/none.yaml"), std::filesystem::path("scenes/none.yaml"));
  EXPECT_EQ(findDataFile("/no/such/scene.yaml"), std::filesystem::path("/no/such/scene.yaml"));
}

TEST(DataFiles, ShippedSceneLoadsByItsDataPathFromAnotherFolder) {
  // Run from the build tree: the source tree's data/ is the fallback folder.
  const auto cwd = std::filesystem::current_path();
  TempDir dir;
  std::filesystem::current_path(dir.path());
  const Scene scene = loadScene("data/scenes/office_01.yaml");
  std::filesystem::current_path(cwd);
  EXPECT_EQ(scene.name, "office_01");
  EXPECT_TRUE(scene.grid != nullptr);
}
