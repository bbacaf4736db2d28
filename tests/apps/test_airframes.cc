// Any airframe a user brings (issue 14): the model owns its mass and inertia unless the scenario
// overrides them, an override is reported (model value, flown value), a vehicle that cannot hover
// is reported up front, not discovered as a crash.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "apps/io/scenario.h"
#include "apps/run/runner.h"
#include "tests/apps/test_util.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

std::string SourcePath(const std::string& rel) { return std::string(QUADSIM_SOURCE_DIR) + "/" + rel; }

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// models/quadrotor.xml with its frame mass replaced by `mass` (text), written with scene.xml into
// a temp folder; returns the model's path.
std::string ThesisModelWithMass(const testing_util::TempDir& tmp, const std::string& mass) {
  std::string xml = ReadFile(SourcePath("models/quadrotor.xml"));
  const std::string from = "mass=\"1.5\" diaginertia";
  const size_t at = xml.find(from);
  EXPECT_NE(at, std::string::npos);
  xml.replace(at, from.size(), "mass=\"" + mass + "\" diaginertia");
  tmp.Write("scene.xml", ReadFile(SourcePath("models/scene.xml")));
  return tmp.Write("my_quad.xml", xml);
}

RunResult Fly(const std::string& scenario, std::vector<std::string> sets) {
  sets.push_back("video.enabled=false");
  RunOptions o;
  o.keep_timeseries = false;
  return RunScenario(LoadScenario(scenario, sets), o);
}

// GIVEN the shipped set point (no mass key) and a user's MJCF whose body is 2.5 kg WHEN flown
// with only --set model=PATH THEN 2.5 kg is flown (metrics.json mass, the controller's mass and
// the echoed scenario), nothing is reported as overridden, and the flight is ok (1 s: the thesis
// gains lift 2.5 kg, T/W = 188.5 N / 24.5 N = 7.7).
TEST(Airframes, AScenarioWithoutMassFliesTheModelsMass) {
  testing_util::TempDir tmp("quadsim_test_airframes");
  const std::string model = ThesisModelWithMass(tmp, "2.5");
  const RunResult r = Fly(SourcePath("apps/scenarios/setpoint.yaml"), {"model=" + model, "duration=1"});
  ASSERT_EQ(r.status, FlightStatus::kOk) << r.error;
  EXPECT_EQ(r.metrics["mass"].get<double>(), 2.5);
  EXPECT_EQ(r.metrics["controller_mass"].get<double>(), 2.5);
  EXPECT_EQ(r.metrics["scenario"]["yaml"]["mass"].get<double>(), 2.5);
  EXPECT_FALSE(r.metrics.contains("overrides"));
  EXPECT_FALSE(r.metrics.contains("airframe_warnings"));
}

// GIVEN the same model WHEN the scenario overrides the mass (--set mass=3) THEN 3 kg is flown and
// metrics.json says so: overrides.mass = {model: 2.5, flown: 3}; the run summary's lines say it.
TEST(Airframes, AMassOverrideIsReportedWithModelAndFlownValue) {
  testing_util::TempDir tmp("quadsim_test_airframes");
  const std::string model = ThesisModelWithMass(tmp, "2.5");
  const std::string setpoint = SourcePath("apps/scenarios/setpoint.yaml");
  const RunResult r = Fly(setpoint, {"model=" + model, "mass=3", "duration=1"});
  ASSERT_EQ(r.status, FlightStatus::kOk) << r.error;
  EXPECT_EQ(r.metrics["mass"].get<double>(), 3.0);
  ASSERT_TRUE(r.metrics.contains("overrides"));
  EXPECT_EQ(r.metrics["overrides"]["mass"]["model"].get<double>(), 2.5);
  EXPECT_EQ(r.metrics["overrides"]["mass"]["flown"].get<double>(), 3.0);
  // the lines: the warning of the set point's sign() at stage timing, then the override
  const std::vector<std::string> lines =
      CheckAirframe(LoadScenario(setpoint, {"model=" + model, "mass=3"})).Lines();
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_EQ(lines[0].rfind("warning: control_rate: stage with sign()", 0), 0u) << lines[0];
  EXPECT_NE(lines[1].find("overrides the model's mass: 2.5 in the model, 3"), std::string::npos)
      << lines[1];
}

// GIVEN the thesis model at 25 kg (T/W = 188.5 / 245.25 = 0.77) WHEN flown THEN the report says
// up front that it cannot hover (metrics.json airframe_warnings and CheckAirframe), and the
// flight is a result (it falls: crashed), not an error.
TEST(Airframes, AVehicleThatCannotHoverIsReportedUpFront) {
  testing_util::TempDir tmp("quadsim_test_airframes");
  const std::string model = ThesisModelWithMass(tmp, "25");
  const std::string setpoint = SourcePath("apps/scenarios/setpoint.yaml");
  const AirframeReport rep = CheckAirframe(LoadScenario(setpoint, {"model=" + model}));
  ASSERT_EQ(rep.warnings.size(), 1u);
  EXPECT_NE(rep.warnings[0].find("thrust-to-weight ratio 0.76"), std::string::npos) << rep.warnings[0];
  const RunResult r = Fly(setpoint, {"model=" + model, "duration=3"});
  EXPECT_NE(r.status, FlightStatus::kError) << r.error;
  ASSERT_TRUE(r.metrics.contains("airframe_warnings"));
  EXPECT_EQ(r.metrics["airframe_warnings"][0].get<std::string>(), rep.warnings[0]);
}

// Issue 20 item 5. GIVEN a user's model without aerodynamic coefficients (quadrotor.xml with the
// three numerics removed) and a scenario with moving air WHEN checked and flown THEN a warning
// says the air does not act on it: in CheckAirframe, in metrics.json airframe_warnings and on
// the CLI's stderr when it is not a terminal; the shipped models all have coefficients, so the
// shipped air scenario and every shipped model in air get no such warning.
TEST(Airframes, AirOnAModelWithoutAeroCoefficientsIsReported) {
  testing_util::TempDir tmp("quadsim_test_airframes");
  std::string xml = ReadFile(SourcePath("models/quadrotor.xml"));
  for (const char* name : {"quadsim_drag_body", "quadsim_drag_rotor", "quadsim_rotor_radius"}) {
    const size_t at = xml.find(std::string("<numeric name=\"") + name);
    ASSERT_NE(at, std::string::npos) << name;
    xml.erase(at, xml.find("/>", at) + 2 - at);
  }
  tmp.Write("scene.xml", ReadFile(SourcePath("models/scene.xml")));
  const std::string model = tmp.Write("no_aero.xml", xml);
  const std::string crosswind = SourcePath("apps/scenarios/dryden_crosswind.yaml");
  const AirframeReport rep = CheckAirframe(LoadScenario(crosswind, {"model=" + model}));
  ASSERT_EQ(rep.warnings.size(), 1u);
  EXPECT_NE(rep.warnings[0].find("has no aerodynamic coefficients"), std::string::npos)
      << rep.warnings[0];
  const RunResult r = Fly(crosswind, {"model=" + model, "duration=0.1"});
  ASSERT_NE(r.status, FlightStatus::kError) << r.error;
  ASSERT_TRUE(r.metrics.contains("airframe_warnings"));
  EXPECT_EQ(r.metrics["airframe_warnings"][0].get<std::string>(), rep.warnings[0]);
  const testing_util::Result cli = testing_util::Quadsim(
      "run " + testing_util::Q(crosswind) + " --no-video --out " + testing_util::Q(tmp.Path("out")) +
      " --set model=" + testing_util::Q(model) + " --set duration=0.1");
  EXPECT_EQ(cli.exit_code, 0) << cli.output;
  EXPECT_NE(cli.output.find("has no aerodynamic coefficients"), std::string::npos) << cli.output;
  // the shipped models carry coefficients: no warning
  EXPECT_TRUE(CheckAirframe(LoadScenario(crosswind)).warnings.empty());
  for (const char* shipped : {"quadrotor_x.xml", "quadrotor_payload.xml", "crazyflie.xml", "heavy_lift.xml"}) {
    const Scenario s = LoadScenario(crosswind, {"model=" + SourcePath(std::string("models/") + shipped)});
    for (const std::string& w : CheckAirframe(s).warnings) {
      EXPECT_EQ(w.find("aerodynamic coefficients"), std::string::npos) << shipped << ": " << w;
    }
  }
}

// GIVEN the thesis vehicle on a figure eight at omega = 3 rad/s with 4 m amplitudes (y = 4
// sin(2 omega t): |a_y| up to 4 x 6^2 = 144 m/s^2, so 1.5 kg x |a + g| >= 216 N against the
// rotors' 188.5 N) THEN "no thrust margin" is reported; the thesis eight (2 m/s^2) has margin.
TEST(Airframes, ATrajectoryBeyondTheThrustIsReported) {
  const AirframeReport rep = CheckAirframe(LoadScenario(
      SourcePath("apps/scenarios/setpoint.yaml"),
      {"trajectory={type: eight, ax: 4, ay: 4, omega: 3}", "duration=3"}));
  ASSERT_EQ(rep.warnings.size(), 1u);
  EXPECT_NE(rep.warnings[0].find("no thrust margin for the trajectory"), std::string::npos)
      << rep.warnings[0];
  // the thesis eight itself has margin
  EXPECT_TRUE(CheckAirframe(LoadScenario(SourcePath("apps/scenarios/eight.yaml"))).warnings.empty());
}

// --- every shipped model flies (issue 14)

// The vehicle models of models/ (every .xml but scene.xml), by file name.
std::vector<std::string> ShippedModels() {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(SourcePath("models"))) {
    const std::string n = e.path().filename().string();
    if (e.path().extension() == ".xml" && n != "scene.xml") out.push_back(n);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The shipped scenarios flying `model` (apps/scenarios/*.yaml whose resolved model is it).
std::vector<Scenario> ScenariosOf(const std::string& model) {
  std::vector<Scenario> out;
  for (const auto& e : fs::directory_iterator(SourcePath("apps/scenarios"))) {
    if (e.path().extension() != ".yaml") continue;
    Scenario s = LoadScenario(e.path().string());
    if (fs::path(s.model).filename().string() == model) out.push_back(s);
  }
  std::sort(out.begin(), out.end(), [](const Scenario& a, const Scenario& b) { return a.file < b.file; });
  return out;
}

class ShippedModel : public testing::TestWithParam<std::string> {};

// GIVEN a shipped model and each law and gains file its shipped ideal-mode scenarios fly it with
// WHEN flown on the thesis circle (50 s) and the thesis set point (20 s) in ideal mode, no wind,
// THEN both are ok (flight status rules of docs/metrics.md: no divergence, no crash). Every model
// must have at least one such scenario. A bldc scenario of a model (its name ends in _bldc) must
// fly its own circle ok too.
TEST_P(ShippedModel, FliesTheCircleAndTheSetPointWithItsShippedGains) {
  const std::string model = GetParam();
  const std::vector<Scenario> scenarios = ScenariosOf(model);
  std::set<std::pair<std::string, std::string>> laws;  // (controller, gains file)
  for (const Scenario& s : scenarios) {
    const std::string stem = fs::path(s.file).stem().string();
    if (stem.size() > 5 && stem.compare(stem.size() - 5, 5, "_bldc") == 0) {
      SCOPED_TRACE(s.file);
      const RunResult r = Fly(s.file, {});
      EXPECT_EQ(r.status, FlightStatus::kOk) << r.error << " at " << r.status_time << " s";
      EXPECT_EQ(s.trajectory, "circle");
      continue;
    }
    if (s.actuation != ActuationMode::kIdeal) continue;
    if (!laws.insert({s.controller, s.gains_file}).second) continue;
    const std::vector<std::pair<std::string, std::string>> flights = {
        {"trajectory={type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}", "duration=50"},
        {"trajectory={type: setpoint, x: 2, y: 2, z: 4}", "duration=20"}};
    for (const auto& [trajectory, duration] : flights) {
      SCOPED_TRACE(s.file + " " + trajectory);
      const RunResult r = Fly(s.file, {trajectory, duration, "wind={type: none}", "actuation=ideal"});
      EXPECT_EQ(r.status, FlightStatus::kOk) << r.error << " at " << r.status_time << " s";
    }
  }
  EXPECT_GE(laws.size(), 1u) << model << ": no shipped ideal-mode scenario flies it";
}

INSTANTIATE_TEST_SUITE_P(Models, ShippedModel, testing::ValuesIn(ShippedModels()),
                         [](const testing::TestParamInfo<std::string>& info) {
                           std::string n = fs::path(info.param).stem().string();
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace
}  // namespace quadsim
