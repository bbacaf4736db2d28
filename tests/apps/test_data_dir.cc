// The run-time lookup of the shipped data (apps/io/data_dir.h, docs/contracts.md): the
// environment variable first, then the install layout next to the executable, then the source
// tree named by a build folder; nothing compiled in.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <gtest/gtest.h>

#include "apps/io/data_dir.h"
#include "apps/io/scenario.h"
#include "tests/apps/test_util.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;
using testing_util::TempDir;

TEST(DataDirTest, EnvironmentVariableWins) {
  // GIVEN an installed layout next to the executable AND a QUADSIM_DATA_DIR
  TempDir tmp("quadsim_data_dir");
  tmp.Write("prefix/share/quadsim/models/quadrotor.xml", "<mujoco/>");
  // THEN the variable is used as given (a trailing '/' dropped)
  EXPECT_EQ(FindDataDir("/some/data/", tmp.Path("prefix/bin/quadsim")), "/some/data");
  // AND an empty variable counts as unset
  EXPECT_EQ(FindDataDir("", tmp.Path("prefix/bin/quadsim")), tmp.Path("prefix/share/quadsim"));
}

TEST(DataDirTest, InstalledLayoutNextToTheExecutable) {
  TempDir tmp("quadsim_data_dir");
  tmp.Write("prefix/share/quadsim/models/quadrotor.xml", "<mujoco/>");
  // a build-tree marker further up must not take precedence over the install
  tmp.Write("quadsim-source-dir", "/elsewhere\n");
  EXPECT_EQ(FindDataDir(nullptr, tmp.Path("prefix/bin/quadsim")), tmp.Path("prefix/share/quadsim"));
}

TEST(DataDirTest, BuildFolderNamesTheSourceTree) {
  // GIVEN a build folder whose top holds quadsim-source-dir, binaries two levels down
  TempDir tmp("quadsim_data_dir");
  tmp.Write("build/quadsim-source-dir", "/src/quadsim\n");
  fs::create_directories(tmp.Path("build/apps"));
  // THEN quadsim (build/apps) and a test (build/tests) find the source tree
  EXPECT_EQ(FindDataDir(nullptr, tmp.Path("build/apps/quadsim")), "/src/quadsim");
  EXPECT_EQ(FindDataDir(nullptr, tmp.Path("build/tests/test_cli")), "/src/quadsim");
}

TEST(DataDirTest, NothingFoundNamesTheInstalledLocation) {
  TempDir tmp("quadsim_data_dir");
  EXPECT_EQ(FindDataDir(nullptr, tmp.Path("bin/quadsim")), tmp.Path("share/quadsim"));
}

TEST(DataDirTest, ThisBuildFindsThisSourceTree) {
  // The test binary lives in this build folder, so the shipped defaults are this source tree's,
  // spelled exactly as before the lookup existed (scripts/equivalence.sh compares the echo).
  if (std::getenv("QUADSIM_DATA_DIR") != nullptr) GTEST_SKIP() << "QUADSIM_DATA_DIR is set";
  EXPECT_EQ(DataDir(), std::string(QUADSIM_SOURCE_DIR));
  EXPECT_EQ(DefaultModelPath(), std::string(QUADSIM_SOURCE_DIR) + "/models/quadrotor.xml");
  EXPECT_EQ(DefaultGainsPath(), std::string(QUADSIM_SOURCE_DIR) + "/apps/gains/thesis.yaml");
  EXPECT_EQ(ScenarioDir(), std::string(QUADSIM_SOURCE_DIR) + "/apps/scenarios");
  EXPECT_TRUE(fs::is_regular_file(DefaultModelPath()));
}

}  // namespace
}  // namespace quadsim
