// Scenario format (apps/io/scenario.h, apps/scenarios/README.md): every shipped scenario loads,
// the docs/contracts.md overrides work on each, relative paths resolve against the scenario's folder, and
// bad input is refused with FILE:LINE: key 'KEY': reason.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/run/runner.h"
#include "apps/io/scenario.h"
#include "tests/apps/test_util.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> ShippedScenarios() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(ScenarioDir())) {
    if (e.path().extension() == ".yaml") out.push_back(e.path().string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// A temp folder per test (tests/apps/test_util.h), named after this binary.
class TempDir : public testing_util::TempDir {
 public:
  TempDir() : testing_util::TempDir("quadsim_test_scenario") {}
};

// The message LoadScenario throws, or "" when it does not throw.
std::string ErrorOf(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    LoadScenario(path, sets);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

TEST(Scenario, ThesisFourAreShipped) {
  for (const char* name : {"setpoint", "circle", "eight", "helix"}) {
    EXPECT_TRUE(fs::is_regular_file(ScenarioDir() + "/" + name + ".yaml")) << name;
  }
}

// docs/contracts.md: `--set mass=10 --set duration=3` must work on every shipped scenario, and every
// shipped scenario references only files that load (model, gains, wind, trajectory).
TEST(Scenario, EveryShippedScenarioLoadsAndTakesTheSpecOverrides) {
  const auto files = ShippedScenarios();
  ASSERT_GE(files.size(), 4u);
  for (const auto& f : files) {
    SCOPED_TRACE(f);
    Scenario s;
    ASSERT_NO_THROW(s = LoadScenario(f, {"mass=10", "duration=3"}));
    ASSERT_TRUE(s.mass.has_value());
    EXPECT_EQ(*s.mass, 10.0);
    EXPECT_EQ(s.duration, 3.0);
    EXPECT_NO_THROW(ValidateScenario(s));
  }
}

// The thesis scenarios are docs/reproduction.md's settings.
TEST(Scenario, ThesisScenariosUseSpecSection6Settings) {
  for (const char* name : {"setpoint", "circle", "eight", "helix"}) {
    SCOPED_TRACE(name);
    const Scenario s = LoadScenario(ScenarioDir() + "/" + name + ".yaml");
    EXPECT_EQ(s.controller, "bsmc");
    EXPECT_EQ(s.actuation, ActuationMode::kIdeal);
    EXPECT_EQ(s.integrator, "rk4");
    EXPECT_EQ(s.dt, 1e-3);
    EXPECT_EQ(s.initial.euler.z(), 0.5);
    // 1.5 kg is the model's (models/quadrotor.xml): the scenario does not override it.
    EXPECT_FALSE(s.mass.has_value());
    EXPECT_EQ(CheckAirframe(s).overrides.size(), 0u);
    EXPECT_EQ(s.duration, std::string(name) == "circle" ? 50.0 : 20.0);
    EXPECT_EQ(s.trajectory, name);
  }
}

TEST(Scenario, SetOverridesNestedKeysListsAndCreatesMaps) {
  TempDir tmp;
  const std::string f = tmp.Write("a.yaml", "duration: 5\nvideo: {fps: 30}\n");
  const Scenario s = LoadScenario(
      f, {"video.fps=60", "wind.type=gust", "wind.amplitude=[0.5, 1.5, 3.5]", "log.rate=200",
          "trajectory.type=circle", "trajectory.radius=2"});
  EXPECT_EQ(s.video.fps, 60);
  EXPECT_EQ(s.duration, 5.0);  // untouched keys keep the file's value
  EXPECT_EQ(s.wind.type, "gust");
  EXPECT_EQ(s.wind.amplitude, Eigen::Vector3d(0.5, 1.5, 3.5));
  EXPECT_EQ(s.log_rate, 200.0);
  EXPECT_EQ(s.trajectory, "circle");
  EXPECT_EQ(s.trajectory_params.at("radius"), "2");
}

TEST(Scenario, RelativeModelAndGainsResolveAgainstTheScenarioFolder) {
  TempDir tmp;
  // A copy of the shipped model and gains next to a scenario in a sub-folder.
  fs::create_directories(fs::path(tmp.path()) / "sub" / "files");
  const std::string src = ScenarioDir() + "/../..";
  fs::copy_file(src + "/models/quadrotor.xml", tmp.path() + "/sub/files/q.xml");
  fs::copy_file(src + "/models/scene.xml", tmp.path() + "/sub/files/scene.xml");
  fs::copy_file(DefaultGainsPath(), tmp.path() + "/sub/files/g.yaml");
  const std::string f =
      tmp.Write("sub/s.yaml", "model: files/q.xml\ngains: files/g.yaml\nduration: 1\n");
  // Loaded from another working folder: the paths still resolve against sub/.
  const Scenario s = LoadScenario(f);
  EXPECT_EQ(fs::path(s.model).lexically_normal(),
            (fs::path(tmp.path()) / "sub/files/q.xml").lexically_normal());
  EXPECT_EQ(fs::path(s.gains_file).lexically_normal(),
            (fs::path(tmp.path()) / "sub/files/g.yaml").lexically_normal());
  EXPECT_NO_THROW(ValidateScenario(s));
}

struct BadCase {
  const char* name;
  const char* yaml;
  std::vector<std::string> sets;
  const char* expect_where;  // ":LINE:" or ": --set ..."
  const char* expect_key;
};

class BadScenario : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadScenario, RefusedNamingFileLineAndKey) {
  const BadCase& c = GetParam();
  TempDir tmp;
  const std::string f = tmp.Write("bad.yaml", c.yaml);
  const std::string msg = ErrorOf(f, c.sets);
  ASSERT_FALSE(msg.empty()) << "accepted";
  EXPECT_EQ(msg.rfind(f, 0), 0u) << msg;  // starts with the file
  EXPECT_NE(msg.find(c.expect_where), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::string("key '") + c.expect_key + "'"), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadScenario,
    ::testing::Values(
        BadCase{"unknown_key", "duration: 2\n\ncolour: red\n", {}, ":3:", "colour"},
        BadCase{"unknown_nested_key", "duration: 2\nvideo:\n  fps: 30\n  fsp: 30\n", {}, ":4:",
                "video.fsp"},
        BadCase{"wrong_type", "duration: two\n", {}, ":1:", "duration"},
        BadCase{"wrong_type_list", "initial:\n  position: 3\n", {}, ":2:", "initial.position"},
        BadCase{"out_of_range", "duration: 2\nmass: -1\n", {}, ":2:", "mass"},
        BadCase{"bad_choice", "controller: pid\n", {}, ":1:", "controller"},
        BadCase{"odd_video_width", "video: {width: 641}\n", {}, ":1:", "video.width"},
        BadCase{"missing_model", "duration: 2\nmodel: nowhere/quad.xml\n", {}, ":2:", "model"},
        BadCase{"missing_gains", "gains: no_gains.yaml\n", {}, ":1:", "gains"},
        BadCase{"bad_log_rate", "log: {rate: 0}\n", {}, ":1:", "log.rate"},
        BadCase{"bad_set_value", "duration: 2\n", {"duration=abc"}, ": --set duration=abc",
                "duration"},
        BadCase{"bad_set_unknown", "duration: 2\n", {"video.fsp=3"}, ": --set video.fsp=3",
                "video.fsp"},
        BadCase{"bad_set_syntax", "duration: 2\n", {"duration"}, ": --set duration",
                "duration"}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

TEST(Scenario, SyntaxErrorNamesTheLine) {
  TempDir tmp;
  const std::string f = tmp.Write("syntax.yaml", "duration: 2\nvideo: {fps: 30\n");
  const std::string msg = ErrorOf(f);
  ASSERT_FALSE(msg.empty());
  EXPECT_EQ(msg.rfind(f + ":", 0), 0u) << msg;
  EXPECT_NE(msg.find("(syntax)"), std::string::npos) << msg;
}

TEST(Scenario, MissingScenarioFile) {
  const std::string msg = ErrorOf("/nonexistent/quadsim/none.yaml");
  EXPECT_NE(msg.find("/nonexistent/quadsim/none.yaml"), std::string::npos) << msg;
}

}  // namespace
}  // namespace quadsim
