// quadsim sweep (apps/study/study_sweep.h): grid expansion, identical tables for 1 and 2 threads,
// outputs, bad sweep files, and the load-envelope bisection against a linear scan.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/io/outputs.h"
#include "apps/io/scenario.h"
#include "apps/run/runner.h"
#include "apps/study/studies.h"
#include "apps/study/study_sweep.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class SweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("quadsim_test_sweep_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  SweepSpec Parse(const std::string& text, const std::vector<std::string>& sets = {}) {
    return ParseSweepSpec(text, (dir_ / "sweep.yaml").string(), dir_.string(), sets);
  }
  // 2 masses x 2 controllers x 2 actuation modes, 1 s flights on the MuJoCo plant.
  static std::string TinyGrid() {
    return "base: " + ScenarioDir() + "/circle.yaml\n"
           "set: {duration: 1}\n"
           "plant: mujoco\n"
           "grid:\n"
           "  mass: [1.5, 10]\n"
           "  controller: [bsmc, {controller: smc, gains: " + ScenarioDir() + "/../gains/smc.yaml}]\n"
           "  actuation: [ideal, bldc]\n"
           "figures: {overlay: mass, max_groups: 1}\n";
  }
  fs::path dir_;
};

// GIVEN the tiny grid THEN 8 runs, the last axis fastest, each scenario carrying its values.
TEST_F(SweepTest, ExpandsTheGridInOrder) {
  const SweepSpec spec = Parse(TinyGrid());
  const std::vector<SweepRun> runs = ExpandGrid(spec);
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[0].label, "mass=1.5 controller=bsmc actuation=ideal");
  EXPECT_EQ(runs[1].label, "mass=1.5 controller=bsmc actuation=bldc");
  EXPECT_EQ(runs[7].label, "mass=10 controller=smc(smc) actuation=bldc");
  EXPECT_DOUBLE_EQ(runs[7].mass, 10.0);
  EXPECT_EQ(runs[7].scenario.controller, "smc");
  EXPECT_EQ(runs[7].scenario.actuation, ActuationMode::kBldc);
  EXPECT_EQ(runs[7].scenario.gains.ToVector(), Gains::SmcDefault().ToVector());
  EXPECT_EQ(runs[0].scenario.gains.ToVector(), Gains::BsmcThesis().ToVector());
  EXPECT_DOUBLE_EQ(runs[3].scenario.duration, 1.0);
  for (const auto& r : runs) EXPECT_EQ(r.scenario.wind.type, "none");
}

// GIVEN the tiny grid WHEN it runs on 1 and on 2 threads THEN runs.csv and every runs/*.json
// are byte-identical; the CSV has a header and 8 rows; the overlay figures exist.
TEST_F(SweepTest, OneAndTwoThreadsGiveIdenticalTables) {
  const SweepSpec spec = Parse(TinyGrid());
  const std::vector<SweepRun> one = RunSweep(spec, 1);
  const std::vector<SweepRun> two = RunSweep(spec, 2);
  EXPECT_EQ(SweepCsv(spec, one), SweepCsv(spec, two));
  const std::string d1 = (dir_ / "one").string(), d2 = (dir_ / "two").string();
  PrepareOutputDir(d1);
  PrepareOutputDir(d2);
  WriteSweepOutputs(d1, spec, one);
  SweepSpec no_figures = spec;
  no_figures.figures = false;
  WriteSweepOutputs(d2, no_figures, two);
  EXPECT_EQ(ReadAll(d1 + "/runs.csv"), ReadAll(d2 + "/runs.csv"));
  for (int i = 0; i < 8; ++i) {
    char name[16];
    std::snprintf(name, sizeof name, "/%04d.json", i);
    EXPECT_EQ(ReadAll(d1 + "/runs" + name), ReadAll(d2 + "/runs" + name)) << name;
  }
  std::istringstream csv(ReadAll(d1 + "/runs.csv"));
  std::string line;
  int rows = 0;
  std::getline(csv, line);
  EXPECT_EQ(line.rfind("run,label,mass,wind,controller,actuation,seed,status,status_time", 0), 0u);
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, 8);
  EXPECT_EQ(one[0].flight.status, FlightStatus::kOk);  // the thesis gains fly the ideal circle at 1.5 kg
  for (std::size_t i = 0; i < one.size(); ++i) {
    EXPECT_EQ(one[i].flight.status, two[i].flight.status) << one[i].label;
    EXPECT_EQ(one[i].flight.iae, two[i].flight.iae) << one[i].label;
  }
  for (const char* f : {"position", "attitude", "path3d"}) {
    const std::string p =
        d1 + "/by_mass_controller-bsmc_actuation-ideal_" + std::string(f) + ".png";
    ASSERT_TRUE(fs::exists(p)) << p;
    EXPECT_GT(fs::file_size(p), 10000u) << p;
  }
}

// Bad sweep files: the message names the file, the line (or --set) and the key.
TEST_F(SweepTest, BadInputNamesFileLineAndKey) {
  auto expect_error = [&](const std::string& text, const std::vector<std::string>& sets,
                          const std::string& needle) {
    try {
      ExpandGrid(Parse(text, sets));  // grid points are resolved (and checked) here
      ADD_FAILURE() << "accepted; expected an error containing: " << needle;
    } catch (const ScenarioError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind((dir_ / "sweep.yaml").string(), 0), 0u) << e.what();
    }
  };
  expect_error("grid: {mass: [1]}\n", {}, "key 'base': required");
  expect_error(TinyGrid() + "grid2: 1\n", {}, ":9: key 'grid2': unknown key");
  // any other grid key is a scenario key: an unknown one is refused when the points are parsed
  expect_error(TinyGrid(), {"grid.payload=[1, 2]"}, "key 'payload': unknown key");
  expect_error(TinyGrid(), {"grid.mass=[1, -2]"}, "key 'grid.mass[1]': masses must be > 0 kg");
  expect_error(TinyGrid(), {"grid.mass=[1, 1]"}, "the value '1' is listed twice");
  expect_error(TinyGrid(), {"grid.wind=[hurricane]"}, "key 'grid.wind[0]': 'hurricane' is not a wind level");
  expect_error(TinyGrid(), {"grid.controller=[pid]"}, "'pid' is not one of: bsmc, smc, bsc");
  expect_error(TinyGrid(), {"grid.actuation=[magic]"}, "'magic' is not one of: ideal, bldc");
  expect_error(TinyGrid(), {"grid.seed=[-1]"}, "seeds must be integers >= 0");
  expect_error(TinyGrid(), {"envelope={min: 1, max: 5}"}, "key 'grid.mass': not allowed with 'envelope'");
  expect_error(TinyGrid(), {"plant=matlab"}, "key 'plant': 'matlab' is not one of");
  // a grid point the scenario parser refuses names the point and the scenario key
  expect_error(TinyGrid(), {"grid.wind=[{type: gust, amplitude: [1, 2]}]"}, "key 'wind.amplitude'");
}

// GIVEN a predicate with a known threshold (on or between grid masses) THEN the bisection
// finds the largest grid mass below it, with
// about log2(N) + 2 probes, and agrees with the linear scan; edge cases (all track, none
// track) are reported as such.
TEST(MassLimit, BisectionAgreesWithScanOnSyntheticThresholds) {
  for (double threshold : {0.5, 0.55, 7.3, 12.0, 19.9}) {
    auto tracks = [&](double m) { return m <= threshold + 1e-9; };
    const MassLimit b = BisectMassLimit(0.5, 20.0, 0.1, tracks);
    const MassLimit s = ScanMassLimit(0.5, 20.0, 0.1, tracks);
    SCOPED_TRACE("threshold " + std::to_string(threshold));
    const double expected = 0.5 + std::floor((threshold - 0.5) / 0.1 + 1e-6) * 0.1;  // on grid
    EXPECT_NEAR(b.limit, expected, 1e-9);
    EXPECT_NEAR(b.first_fail, expected + 0.1, 1e-9);
    EXPECT_EQ(b.limit, s.limit);
    EXPECT_EQ(b.first_fail, s.first_fail);
    EXPECT_LE(b.probed.size(), 2u + 8u);  // N = 195: ceil(log2 195) = 8 halvings
  }
  const MassLimit all = BisectMassLimit(0.5, 20.0, 0.1, [](double) { return true; });
  EXPECT_DOUBLE_EQ(all.limit, 20.0);
  EXPECT_TRUE(std::isnan(all.first_fail));
  const MassLimit none = BisectMassLimit(0.5, 20.0, 0.1, [](double) { return false; });
  EXPECT_TRUE(std::isnan(none.limit));
  EXPECT_DOUBLE_EQ(none.first_fail, 0.5);
}

// GIVEN a small real case: BSMC on the circle for 4 s on the analytic plant, tracking meaning
// "ok and within 0.2 m of the reference over the last 0.8 s", masses 8..20 kg on a 0.5 kg grid
// WHEN the envelope runs (bisection through RunEnvelope) and a linear scan flies every mass up
// to the first failure with the same criterion
// THEN the bisection brackets exactly the scan's limit: limit tracks, limit + 0.5 kg fails,
// and both equal the scan's.
TEST_F(SweepTest, EnvelopeBisectionBracketsTheLinearScan) {
  const SweepSpec spec = Parse("base: " + ScenarioDir() + "/circle.yaml\n"
                               "set: {duration: 4}\n"
                               "plant: analytic\n"
                               "envelope: {min: 8, max: 20, resolution: 0.5, final_error: 0.2}\n");
  const std::vector<EnvelopeRow> rows = RunEnvelope(spec, 2);
  ASSERT_EQ(rows.size(), 1u);
  const MassLimit& b = rows[0].limit;
  ASSERT_FALSE(std::isnan(b.limit));
  ASSERT_FALSE(std::isnan(b.first_fail));
  FlyOptions o;
  o.plant = StudyPlant::kAnalytic;
  auto tracks = [&](double m) {
    std::ostringstream os;
    os.precision(17);
    os << "mass=" << m;
    const Scenario s = LoadScenario(ScenarioDir() + "/circle.yaml", {"duration=4", os.str()});
    return Tracks(spec.envelope, Fly(s, o));
  };
  const MassLimit scan = ScanMassLimit(8, 20, 0.5, tracks);
  EXPECT_EQ(b.limit, scan.limit);
  EXPECT_EQ(b.first_fail, scan.first_fail);
  EXPECT_TRUE(tracks(b.limit));
  EXPECT_FALSE(tracks(b.first_fail));
  EXPECT_NEAR(b.first_fail - b.limit, 0.5, 1e-9);
  EXPECT_LT(rows[0].probes.size(), scan.probed.size());
  // outputs
  const std::string out = (dir_ / "env").string();
  PrepareOutputDir(out);
  WriteEnvelopeOutputs(out, spec, rows);
  const std::string csv = ReadAll(out + "/envelope.csv");
  EXPECT_NE(csv.find("none,bsmc,ideal,1,"), std::string::npos) << csv;
  EXPECT_NE(ReadAll(out + "/envelope.md").find("| none | bsmc | ideal |"), std::string::npos);
}

// Key axes: any scenario key, dotted, swept like `--set key=value`.
// GIVEN a grid over two key axes beside a named one, on the analytic plant
// THEN the grid is their product in file order (named axes first), each point's scenario carries
// the values as `--set` would give them, runs.csv keeps the named columns and adds one per key
// after `seed` (a list value quoted), and a point's flight equals the `--set` flight bit for bit.
TEST_F(SweepTest, KeyAxesSweepAnyScenarioKey) {
  const std::string text = "base: " + ScenarioDir() + "/circle.yaml\n"
                           "set: {duration: 0.5}\n"
                           "plant: analytic\n"
                           "grid:\n"
                           "  \"initial.position\": [[0, 0, 0], [0.1, 0, 0]]\n"
                           "  controller: [bsmc, smc]\n"
                           "  controller_mass: [1.5, 1.8]\n"
                           "figures: false\n";
  const SweepSpec spec = Parse(text);
  ASSERT_EQ(spec.axes.size(), 7u);
  EXPECT_EQ(spec.axes[5].name, "initial.position");
  EXPECT_EQ(spec.axes[6].name, "controller_mass");
  const std::vector<SweepRun> runs = RunSweep(spec, 2);
  ASSERT_EQ(runs.size(), 8u);
  EXPECT_EQ(runs[0].label, "controller=bsmc initial.position=[0, 0, 0] controller_mass=1.5");
  EXPECT_EQ(runs[7].label, "controller=smc initial.position=[0.1, 0, 0] controller_mass=1.8");
  EXPECT_DOUBLE_EQ(runs[3].scenario.initial.position.x(), 0.1);
  ASSERT_TRUE(runs[3].scenario.controller_mass.has_value());
  EXPECT_DOUBLE_EQ(*runs[3].scenario.controller_mass, 1.8);
  const Scenario by_set = LoadScenario(ScenarioDir() + "/circle.yaml",
                                       {"duration=0.5", "controller=smc", "gains=~",
                                        "gains_override=~", "initial.position=[0.1, 0, 0]",
                                        "controller_mass=1.8"});
  FlyOptions o;
  o.plant = StudyPlant::kAnalytic;
  const Flight f = Fly(by_set, o);
  EXPECT_EQ(f.iae, runs[7].flight.iae);
  EXPECT_EQ(f.chattering, runs[7].flight.chattering);
  const std::string csv = SweepCsv(spec, runs);
  EXPECT_EQ(csv.rfind("run,label,mass,wind,controller,actuation,seed,initial.position,"
                      "controller_mass,status,status_time",
                      0),
            0u)
      << csv;
  EXPECT_NE(csv.find(",smc,ideal,1,\"[0.1, 0, 0]\",1.8,ok,"), std::string::npos) << csv;
  EXPECT_EQ(SweepCsv(spec, RunSweep(spec, 1)), csv);
}

// Bad key axes are refused when the grid points are parsed (before any flight), naming the
// study file, the line of the axis value, the key and the scenario's problem.
TEST_F(SweepTest, BadKeyAxesNameTheAxisLine) {
  auto error_of = [&](const std::string& grid) -> std::string {
    try {
      ExpandGrid(Parse("base: " + ScenarioDir() + "/circle.yaml\nplant: analytic\ngrid:\n" +
                       grid));
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "accepted";
  };
  const std::string file = (dir_ / "sweep.yaml").string();
  // line 6: the second value of the axis on line 4
  std::string e = error_of("  duration:\n    - 1\n    - -3\n");
  EXPECT_EQ(e.rfind(file + ":6: key 'grid.duration[1]': grid point 'duration=-3': key 'duration'", 0),
            0u) << e;
  e = error_of("  \"wind.sigmaa\": [1]\n");
  EXPECT_EQ(e.rfind(file + ":4: key 'grid.wind.sigmaa[0]': grid point 'wind.sigmaa=1': key 'wind", 0),
            0u) << e;
  e = error_of("  dt: 0.001\n");
  EXPECT_EQ(e.rfind(file + ":4: key 'grid.dt': expected a list of values", 0), 0u) << e;
  e = error_of("  dt: [0.001, 0.001]\n");
  EXPECT_NE(e.find("key 'grid.dt': the value '0.001' is listed twice"), std::string::npos) << e;
  e = error_of("  \"a..b\": [1]\n");
  EXPECT_NE(e.find("key 'grid.a..b': not a scenario key"), std::string::npos) << e;
  // a point refused in combination names the point (and the study file)
  e = error_of("  duration: [1e7]\n  dt: [1e-6]\n");
  EXPECT_EQ(e.rfind(file, 0), 0u) << e;
  EXPECT_NE(e.find("grid point 'duration=1e7 dt=1e-6': "), std::string::npos) << e;
}

// Sweep overlays draw each flight's reference when the swept key moves it (issue 20 item 7:
// the figure drew the first flight's only). GIVEN set-point flights at z = 2 and z = 3 m (the
// swept key trajectory.z) and one more at z = 2, THEN the z reference is drawn for the first
// two (the third repeats the first), the x reference once (every flight's is the same), and the
// figure renders with them.
TEST_F(SweepTest, OverlaysDrawEachDistinctReference) {
  const std::string base = ScenarioDir() + "/setpoint.yaml";
  std::vector<Flight> flights;
  for (const char* z : {"2", "3", "2"}) {
    const Scenario s = LoadScenario(base, {"duration=0.5", std::string("trajectory.z=") + z});
    FlyOptions o;
    o.plant = StudyPlant::kAnalytic;
    o.trace_dt = 0.01;
    flights.push_back(Fly(s, o));
    ASSERT_EQ(flights.back().status, FlightStatus::kOk);
  }
  std::vector<OverlayCurve> curves;
  for (std::size_t i = 0; i < flights.size(); ++i) {
    curves.push_back({"z=" + std::to_string(i), &flights[i].trace});
  }
  EXPECT_EQ(DistinctReferences(curves, {"z_des"}), (std::vector<std::size_t>{0, 1}));
  EXPECT_EQ(DistinctReferences(curves, {"x_des"}), (std::vector<std::size_t>{0}));
  EXPECT_EQ(DistinctReferences(curves, {"x_des", "y_des", "z_des"}),
            (std::vector<std::size_t>{0, 1}));
  const std::string png = (dir_ / "position.png").string();
  WriteOverlayFigure(png, "set point, trajectory.z", curves, PositionPanels());
  EXPECT_GT(fs::file_size(png), 1000u);
  const std::string path3d = (dir_ / "path3d.png").string();
  WritePath3dFigure(path3d, "set point, trajectory.z", curves);
  EXPECT_GT(fs::file_size(path3d), 1000u);
}

// Issue 21 item 2: every grid point was validated on one thread with its own MuJoCo model copy
// (~3 ms each: minutes before the first of 100,000 flights). GIVEN 3 masses x 40 seeds THEN the
// model stage is built 3 times (once per distinct model), and a point the model stage refuses is
// reported as the first bad point in grid order, with the same message on 1 and 3 threads.
TEST_F(SweepTest, ValidatesEachDistinctModelOnceAndNamesTheFirstBadPoint) {
  std::string seeds;
  for (int i = 0; i < 40; ++i) seeds += (i ? ", " : "") + std::to_string(i);
  const SweepSpec spec = Parse("base: " + ScenarioDir() + "/setpoint.yaml\nplant: analytic\n"
                               "grid:\n  mass: [1, 2, 3]\n  seed: [" + seeds + "]\n");
  const std::vector<SweepRun> runs = ExpandGrid(spec, 2);
  ASSERT_EQ(runs.size(), 120u);
  std::vector<const Scenario*> points;
  for (const SweepRun& r : runs) points.push_back(&r.scenario);
  EXPECT_EQ(ValidateScenarios(points, 2), 3u);
  EXPECT_EQ(ValidateScenarios(points, 1), 3u);

  // The thesis vehicle's inertia x [5, 1, 1] breaks I_yy + I_zz >= I_xx: no rigid body, refused
  // by the model stage (not the reader) at every point of the second value, the first at run 1.
  const std::string text = "base: " + ScenarioDir() + "/setpoint.yaml\nplant: analytic\n"
                           "grid:\n  seed: [0, 1, 2, 3, 4, 5]\n"
                           "  \"mismatch.inertia\": [[1, 1, 1], [5, 1, 1]]\n";
  auto error_of = [&](int threads) -> std::string {
    try {
      ExpandGrid(Parse(text), threads);
    } catch (const ScenarioError& e) {
      return e.what();
    }
    return "accepted";
  };
  const std::string one = error_of(1);
  EXPECT_EQ(one.rfind((dir_ / "sweep.yaml").string() +
                          ":5: key 'grid.mismatch.inertia[1]': grid point 'seed=0 "
                          "mismatch.inertia=[5, 1, 1]': key 'mismatch': ", 0),
            0u) << one;
  for (int threads : {2, 3}) EXPECT_EQ(error_of(threads), one);
}

// Issue 21 item 2: with figures every flight kept its trace (0.3 MB for 20 s), though the
// figures draw only max_groups groups: 40,000 flights held GBs. GIVEN 2 masses x 10 seeds,
// overlay mass, max_groups 2 THEN only the 4 flights of the 2 drawn groups keep a trace; and
// the study flies alike from a folder whose name holds a dot (x.y/ and xy/, same runs.csv).
TEST_F(SweepTest, KeepsTracesOnlyForTheFlightsAFigureDraws) {
  const std::string grid =
      "plant: analytic\nset: {duration: 0.2}\n"
      "grid:\n  mass: [1, 2]\n  seed: [0, 1, 2, 3, 4, 5, 6, 7, 8, 9]\n"
      "figures: {overlay: mass, max_groups: 2}\n";
  std::string csv[2];
  int k = 0;
  for (const char* folder : {"x.y", "xy"}) {
    const fs::path d = dir_ / folder;
    fs::create_directories(d);
    std::ofstream(d / "scn.yaml") << "duration: 1\nvideo: {enabled: false}\n";
    const SweepSpec spec =
        ParseSweepSpec("base: scn.yaml\n" + grid, (d / "sweep.yaml").string(), d.string(), {});
    const std::vector<SweepRun> runs = RunSweep(spec, 2);
    ASSERT_EQ(runs.size(), 20u);
    int traced = 0;
    for (const SweepRun& r : runs) traced += r.flight.trace.rows() > 0 ? 1 : 0;
    EXPECT_EQ(traced, 4) << folder;
    // the drawn ones: seeds 0 and 1 of each mass (runs 0, 1, 10, 11)
    for (int i : {0, 1, 10, 11}) EXPECT_GT(runs[i].flight.trace.rows(), 1u) << folder << " " << i;
    csv[k++] = SweepCsv(spec, runs);
  }
  EXPECT_EQ(csv[0], csv[1]);
}

}  // namespace
}  // namespace quadsim
