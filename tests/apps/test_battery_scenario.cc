// The scenario key `battery:` (apps/scenarios/README.md): read and checked (bad input names
// file, line and key; only with actuation: bldc), flown by the MuJoCo runner with the battery
// columns of timeseries.csv, and a small pack ends the flight battery_depleted where its logged
// terminal voltage crosses the cutoff. Without the key nothing changes (no battery columns).
//
// Tolerances: the logged rows are the plant's own supply, so V = E(SoC) - R I holds to the
// solve's round-off (1e-9 V); the status time is the first row whose voltage is below the
// cutoff (exact: the same numbers).
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/io/scenario.h"
#include "apps/run/runner.h"
#include "controller/sim/columns.h"
#include "plugin/quad_model.h"
#include "tests/apps/test_util.h"

namespace quadsim {
namespace {

class TempDir : public testing_util::TempDir {
 public:
  TempDir() : testing_util::TempDir("quadsim_test_battery_scenario") {}
};

std::string ErrorOf(const std::string& path, const std::vector<std::string>& sets = {}) {
  try {
    LoadScenario(path, sets);
  } catch (const ScenarioError& e) {
    return e.what();
  }
  return "";
}

const char* kGood =
    "actuation: bldc\n"
    "gains: ../studies/results/bsmc_bldc.gains.yaml\n"
    "battery:\n"
    "  cells: 6\n"
    "  capacity: 0.5\n"
    "  r_internal: 0.05\n"
    "  soc0: 0.8\n";

TEST(BatteryScenario, KeysAreReadWithTheLipoCurveByDefault) {
  const Scenario s = ParseScenario(kGood, "good.yaml", QUADSIM_SOURCE_DIR "/apps/scenarios");
  ASSERT_TRUE(s.battery.has_value());
  EXPECT_EQ(s.battery->cells, 6);
  EXPECT_DOUBLE_EQ(s.battery->capacity_ah, 0.5);
  EXPECT_DOUBLE_EQ(s.battery->r_internal, 0.05);
  EXPECT_DOUBLE_EQ(s.battery->soc0, 0.8);
  EXPECT_DOUBLE_EQ(s.battery->cutoff_volts, 3.3);
  EXPECT_EQ(s.battery->cutoff_soc, 0.0);
  EXPECT_EQ(s.battery->ocv.size(), LipoCellOcv().size());
  EXPECT_EQ(TimeSeriesGroups(s), std::vector<std::string>{"battery"});

  const Scenario t = ParseScenario(
      std::string(kGood) + "  ocv: [[0, 3.0], [0.5, 3.6], [1, 4.0]]\n  cutoff_soc: 0.2\n",
      "good.yaml", QUADSIM_SOURCE_DIR "/apps/scenarios");
  ASSERT_EQ(t.battery->ocv.size(), 3u);
  EXPECT_DOUBLE_EQ(t.battery->ocv[1].soc, 0.5);
  EXPECT_DOUBLE_EQ(t.battery->ocv[1].volts, 3.6);
  EXPECT_DOUBLE_EQ(t.battery->cutoff_soc, 0.2);

  const Scenario none = ParseScenario("actuation: bldc\n", "none.yaml", ".");
  EXPECT_FALSE(none.battery.has_value());
  EXPECT_TRUE(TimeSeriesGroups(none).empty());
}

struct BadCase {
  const char* name;
  const char* yaml;
  const char* where;  // ":LINE:"
  const char* key;
  const char* what;   // part of the problem's text
};

class BadBattery : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadBattery, RefusedNamingFileLineKeyAndProblem) {
  const BadCase& c = GetParam();
  TempDir tmp;
  const std::string f = tmp.Write("bad.yaml", c.yaml);
  const std::string msg = ErrorOf(f);
  ASSERT_FALSE(msg.empty()) << "accepted";
  EXPECT_EQ(msg.rfind(f, 0), 0u) << msg;
  EXPECT_NE(msg.find(c.where), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::string("key '") + c.key + "'"), std::string::npos) << msg;
  EXPECT_NE(msg.find(c.what), std::string::npos) << msg;
}

INSTANTIATE_TEST_SUITE_P(
    Cases, BadBattery,
    ::testing::Values(
        BadCase{"ideal_actuation", "duration: 1\nbattery: {cells: 6, capacity: 1}\n", ":2:",
                "battery", "actuation: bldc"},
        BadCase{"not_a_map", "actuation: bldc\nbattery: 6\n", ":2:", "battery", "expected a map"},
        BadCase{"no_cells", "actuation: bldc\nbattery:\n  capacity: 1\n", ":3:", "battery.cells",
                "required"},
        BadCase{"no_capacity", "actuation: bldc\nbattery:\n  cells: 4\n", ":3:",
                "battery.capacity", "required"},
        BadCase{"zero_cells", "actuation: bldc\nbattery:\n  cells: 0\n  capacity: 1\n", ":3:",
                "battery.cells", ""},
        BadCase{"negative_capacity", "actuation: bldc\nbattery:\n  cells: 4\n  capacity: -1\n",
                ":4:", "battery.capacity", ""},
        BadCase{"soc0_above_one",
                "actuation: bldc\nbattery:\n  cells: 4\n  capacity: 1\n  soc0: 1.5\n", ":5:",
                "battery.soc0", ""},
        BadCase{"unknown_curve",
                "actuation: bldc\nbattery:\n  cells: 4\n  capacity: 1\n  ocv: nimh\n", ":5:",
                "battery.ocv", "lipo"},
        BadCase{"curve_point_not_a_pair",
                "actuation: bldc\nbattery:\n  cells: 4\n  capacity: 1\n  ocv:\n    - [0, 3]\n"
                "    - [1]\n",
                ":7:", "battery.ocv", "2"},
        BadCase{"curve_not_increasing",
                "actuation: bldc\nbattery:\n  cells: 4\n  capacity: 1\n"
                "  ocv: [[0, 3], [0.6, 3.5], [0.4, 3.8]]\n",
                ":5:", "battery.ocv", "increase"},
        BadCase{"both_cutoffs",
                "actuation: bldc\nbattery:\n  cells: 4\n  capacity: 1\n  cutoff: 3.2\n"
                "  cutoff_soc: 0.1\n",
                ":6:", "battery.cutoff_soc", "either"},
        BadCase{"unknown_key",
                "actuation: bldc\nbattery:\n  cells: 4\n  capacity: 1\n  chemistry: lipo\n",
                ":5:", "battery.chemistry", ""}),
    [](const ::testing::TestParamInfo<BadCase>& i) { return std::string(i.param.name); });

// GIVEN the bldc circle with the bldc-tuned gains on a 6S pack of 0.02 Ah from 60 % WHEN run
// THEN the time series carries soc, battery_v and battery_i after the base columns, the SoC
// falls, every row has V = 6 OCV(SoC) - R I, and the flight ends battery_depleted at the first
// row whose voltage is below 6 x 3.3 V.
TEST(BatteryScenario, ASmallPackEndsTheFlightBatteryDepleted) {
  Scenario s = LoadScenario(QUADSIM_SOURCE_DIR "/apps/scenarios/circle.yaml",
                            // a --set path is relative to the working folder: absolute here
                            {"actuation=bldc",
                             "gains=" QUADSIM_SOURCE_DIR "/apps/studies/results/bsmc_bldc.gains.yaml",
                             "battery={cells: 6, capacity: 0.02, r_internal: 0.08, soc0: 0.6}",
                             "duration=60", "video.enabled=false"});
  RunOptions o;
  o.keep_timeseries = true;
  const RunResult r = RunScenario(s, o);
  ASSERT_NE(r.status, FlightStatus::kError) << r.error;
  const std::vector<std::string> base = TimeSeriesColumnNames();
  ASSERT_EQ(r.timeseries.columns.size(), base.size() + 3);
  EXPECT_EQ(r.timeseries.columns[base.size()], "soc");
  EXPECT_EQ(r.timeseries.columns[base.size() + 1], "battery_v");
  EXPECT_EQ(r.timeseries.columns[base.size() + 2], "battery_i");
  const std::vector<double> t = r.timeseries.Column("t");
  const std::vector<double> soc = r.timeseries.Column("soc");
  const std::vector<double> v = r.timeseries.Column("battery_v");
  const std::vector<double> i = r.timeseries.Column("battery_i");
  ASSERT_GT(t.size(), 100u);
  const Battery b(*s.battery, Airframe::Thesis());  // only its OCV table is used
  std::size_t first_below = t.size();
  for (std::size_t k = 0; k < t.size(); ++k) {
    if (k + 1 < t.size()) {
      ASSERT_NEAR(v[k], 6 * b.CellOcv(soc[k]) - 0.08 * i[k], 1e-9) << t[k];
    }
    if (k > 0) ASSERT_LE(soc[k], soc[k - 1]) << t[k];
    if (first_below == t.size() && v[k] < 6 * 3.3) first_below = k;
  }
  EXPECT_EQ(r.status, FlightStatus::kBatteryDepleted) << r.flight.status_reason;
  ASSERT_LT(first_below, t.size());
  EXPECT_DOUBLE_EQ(r.status_time, t[first_below]);
  EXPECT_EQ(first_below, t.size() - 1);  // the flight ends at that row
  EXPECT_GT(r.status_time, 5.0);         // it flew, and the pack drained while it did
  EXPECT_LT(soc.back(), 0.1);
  EXPECT_NE(r.flight.status_reason.find("terminal voltage"), std::string::npos);
}

// Issue 20 item 4. GIVEN the shipped battery_circle.yaml (the law at every RK4 stage with `sign`
// switching, so the stage commands differ within a step) WHEN `quadsim run` writes its
// timeseries.csv THEN the battery can be rebuilt from that file alone: with the scenario's pack
// and the model's motor, every row's battery_v and battery_i are Battery::Solve(soc, u1..u4,
// w1..w4) of the same row, and the next row's soc is soc - battery_i dt / (3600 C). The CSV
// holds shortest round-trip doubles, so this is exact up to the solve's round-off: 1e-9 V and
// 1e-9 A, 1e-15 of SoC. (The last row is left out: no step follows it.) Solving the supply from
// the first stage's command instead, as before, put the rebuilt voltage up to 0.15 V off.
TEST(BatteryScenario, TheBatteryIsRebuiltFromItsOwnLog) {
  TempDir tmp;
  const std::string scenario = QUADSIM_SOURCE_DIR "/apps/scenarios/battery_circle.yaml";
  const std::string out = tmp.Path("out");
  const testing_util::Result r = testing_util::Quadsim(
      "run " + testing_util::Q(scenario) + " --no-video --quiet --out " + testing_util::Q(out) +
      " --set figures.enabled=false");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream csv(out + "/timeseries.csv");
  ASSERT_TRUE(csv) << r.output;
  std::string line;
  std::getline(csv, line);
  std::map<std::string, std::size_t> col;
  {
    std::stringstream ss(line);
    std::string name;
    for (std::size_t i = 0; std::getline(ss, name, ','); ++i) col[name] = i;
  }
  for (const char* c : {"t", "u1", "u2", "u3", "u4", "w1", "w2", "w3", "w4", "soc", "battery_v",
                        "battery_i"}) {
    ASSERT_TRUE(col.count(c)) << c;
  }
  std::vector<std::vector<double>> rows;
  while (std::getline(csv, line)) {
    std::vector<double> row;
    std::stringstream ss(line);
    std::string cell;
    while (std::getline(ss, cell, ',')) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  ASSERT_GT(rows.size(), 1000u);
  const Scenario s = LoadScenario(scenario);
  auto quad = QuadModel::Load(s.model);
  quad->SetMode(ActuationMode::kBldc);
  const Battery b(*s.battery, quad->airframe());
  double worst_v = 0.0, worst_i = 0.0, worst_soc = 0.0;
  for (std::size_t k = 0; k + 1 < rows.size(); ++k) {
    const std::vector<double>& x = rows[k];
    Eigen::Vector4d u, w;
    for (int j = 0; j < 4; ++j) {
      u[j] = x[col["u" + std::to_string(j + 1)]];
      w[j] = x[col["w" + std::to_string(j + 1)]];
    }
    const SupplyPoint p = b.Solve(x[col["soc"]], u, w);
    worst_v = std::max(worst_v, std::abs(p.voltage - x[col["battery_v"]]));
    worst_i = std::max(worst_i, std::abs(p.current - x[col["battery_i"]]));
    const double next = b.SocAfter(x[col["soc"]], x[col["battery_i"]], s.dt);
    worst_soc = std::max(worst_soc, std::abs(next - rows[k + 1][col["soc"]]));
  }
  std::printf("[measured] battery_circle rebuilt from timeseries.csv (%zu rows): |dV| <= %.3g V, "
              "|dI| <= %.3g A, |dSoC| <= %.3g\n",
              rows.size(), worst_v, worst_i, worst_soc);
  EXPECT_LT(worst_v, 1e-9);
  EXPECT_LT(worst_i, 1e-9);
  EXPECT_LT(worst_soc, 1e-15);
}

// GIVEN a battery on an ideal-actuation scenario WHEN `quadsim run` THEN exit 2, the message
// names the file, the line, both keys, and nothing is written.
TEST(BatteryScenario, TheCommandLineRefusesABatteryWithoutBldcAndWritesNothing) {
  TempDir tmp;
  const std::string f =
      tmp.Write("ideal.yaml", "duration: 1\nbattery: {cells: 6, capacity: 1}\n");
  const std::string out = tmp.path() + "/out";
  const testing_util::Result r =
      testing_util::Quadsim("run " + testing_util::Q(f) + " --out " + testing_util::Q(out));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(f + ":2:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("key 'battery'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("actuation: bldc"), std::string::npos) << r.output;
  EXPECT_FALSE(std::filesystem::exists(out));
}

TEST(BatteryScenario, WithoutTheKeyTheTimeSeriesHasTheBaseColumns) {
  Scenario s = LoadScenario(QUADSIM_SOURCE_DIR "/apps/scenarios/circle.yaml",
                            {"duration=0.1", "video.enabled=false"});
  RunOptions o;
  o.keep_timeseries = true;
  const RunResult r = RunScenario(s, o);
  EXPECT_EQ(r.timeseries.columns, TimeSeriesColumnNames());
}

}  // namespace
}  // namespace quadsim
