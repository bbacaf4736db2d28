// Control laws through the C ABI (controller/abi/quadsim_law.h, issue 13): the super-twisting
// example from its shared library flies bit for bit as the same code linked in; it flies the
// circle and the set point, and chatters less than BSMC under a sampled controller; every
// broken library (tests/apps/laws/bad_law.cc) is refused with exit 2 and a message naming the
// library and the symbol or key, or, failing mid-flight, ends the flight as a result; tune,
// sweep and compare take a loaded law.
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <yaml-cpp/yaml.h>

#include "apps/io/scenario.h"
#include "apps/run/runner.h"
#include "apps/study/isolated_flight.h"
#include "apps/study/studies.h"
#include "apps/study/study_sweep.h"
#include "apps/study/study_compare.h"
#include "apps/study/study_tune.h"
#include "controller/abi/law_library.h"
#include "controller/abi/quadsim_law.h"
#include "tests/apps/test_util.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;
using testing_util::Q;
using testing_util::Quadsim;
using testing_util::Result;
using testing_util::TempDir;

const std::string kSource = QUADSIM_SOURCE_DIR;
const std::string kSta = QUADSIM_STA_LIBRARY;
std::string Bad(const std::string& kind) {
  return std::string(QUADSIM_BAD_LAW_DIR) + "/libbad_law_" + kind + ".so";
}

// The example law's functions as linked into this program (libquadsim_sta_static.a).
std::shared_ptr<const LawLibrary> LinkedSta() {
  LawFunctions f;
  f.abi_version = &quadsim_law_abi_version;
  f.name = &quadsim_law_name;
  f.params = &quadsim_law_params;
  f.create = &quadsim_law_create;
  f.reset = &quadsim_law_reset;
  f.commit = &quadsim_law_commit;
  f.compute = &quadsim_law_compute;
  f.destroy = &quadsim_law_destroy;
  std::string error;
  auto lib = LawLibrary::FromFunctions(f, "linked", &error);
  EXPECT_TRUE(lib) << error;
  return lib;
}

// The shipped scenario `file` flown by the example law (from its library).
Scenario StaScenario(const std::string& file, std::vector<std::string> overrides = {}) {
  overrides.insert(overrides.begin(), {"controller={plugin: '" + kSta + "'}", "switching=~",
                                       "video.enabled=false", "figures.enabled=false"});
  return LoadScenario(kSource + "/apps/scenarios/" + file, overrides);
}

TEST(OwnLaw, LoadedLibraryFliesBitForBitAsTheLinkedCode) {
  Scenario loaded = StaScenario("circle.yaml", {"duration=5"});
  ASSERT_TRUE(loaded.law);
  EXPECT_EQ(loaded.controller, "sta");
  Scenario linked = loaded;
  linked.law = LinkedSta();
  ASSERT_NE(linked.law.get(), loaded.law.get());
  // MuJoCo plant, every logged column of every step.
  const RunResult a = RunScenario(loaded), b = RunScenario(linked);
  ASSERT_EQ(a.status, FlightStatus::kOk) << a.error;
  ASSERT_EQ(a.timeseries.data.size(), b.timeseries.data.size());
  ASSERT_GT(a.timeseries.rows(), 4000u);
  EXPECT_EQ(0, std::memcmp(a.timeseries.data.data(), b.timeseries.data.data(),
                           a.timeseries.data.size() * sizeof(double)));
  // The analytic plant with a held controller (sampled every step).
  FlyOptions o;
  o.plant = StudyPlant::kAnalytic;
  loaded.control_rate = linked.control_rate = 1.0 / loaded.dt;
  const Flight fa = Fly(loaded, o), fb = Fly(linked, o);
  for (int c = 0; c < 6; ++c) EXPECT_EQ(fa.iae[c], fb.iae[c]) << c;
  EXPECT_EQ(fa.chattering, fb.chattering);
}

// Tolerances: the thesis's own BSMC ends the circle within about 0.03 m and holds the set
// point to well under 1 cm (docs/reproduction.md); a working second-order sliding mode must do
// at least as well as 0.05 m (circle) and 0.01 m (set point) over the last 20 % of the run.
TEST(OwnLaw, SuperTwistingFliesTheCircleAndTheSetPoint) {
  FlyOptions o;  // MuJoCo plant, controller at every RK4 stage
  const Flight circle = Fly(StaScenario("circle.yaml"), o);
  EXPECT_EQ(circle.status, FlightStatus::kOk) << circle.status_reason;
  EXPECT_LT(circle.final_error, 0.05);
  const Flight setpoint = Fly(StaScenario("setpoint.yaml"), o);
  EXPECT_EQ(setpoint.status, FlightStatus::kOk) << setpoint.status_reason;
  EXPECT_LT(setpoint.final_error, 0.01);
}

// Under a zero-order hold at 1 kHz BSMC's sign() attitude switching shows step by step; the
// super-twisting law's control is continuous (its switching acts through an integral), so its
// torque chattering index must be lower. No tolerance: a strict comparison of the two indices.
TEST(OwnLaw, SuperTwistingChattersLessThanBsmcUnderAHeldController) {
  FlyOptions o;
  o.plant = StudyPlant::kAnalytic;
  const Flight sta = Fly(StaScenario("circle.yaml", {"control_rate=1000"}), o);
  const Flight bsmc = Fly(
      LoadScenario(kSource + "/apps/scenarios/circle.yaml",
                   {"video.enabled=false", "figures.enabled=false", "control_rate=1000"}),
      o);
  ASSERT_EQ(sta.status, FlightStatus::kOk);
  ASSERT_EQ(bsmc.status, FlightStatus::kOk);
  for (int k = 1; k < 4; ++k) {
    EXPECT_LT(sta.chattering[k], bsmc.chattering[k]) << "torque " << k;
  }
}

// A law that commands the four rotors (ControlOutput::rotors): equal rotors at the hover
// square plus a PD on height lift it to the set point's 4 m (no attitude error to correct, so
// equal rotors suffice). 0.05 m: the PD (4, 3 1/s) settles within 5 s and the run lasts 8 s.
TEST(OwnLaw, ARotorCommandingLawFliesTheHeight) {
  TempDir tmp("quadsim_own_law");
  const std::string scn = tmp.Write(
      "rotors.yaml", "controller: {plugin: '" + Bad("rotors") +
                         "'}\ntrajectory: {type: setpoint, x: 0, y: 0, z: 4}\nduration: 8\n"
                         "initial: {euler: [0, 0, 0]}\nvideo: {enabled: false}\n");
  const RunResult r = RunScenario(LoadScenario(scn));
  ASSERT_EQ(r.status, FlightStatus::kOk) << r.error;
  const std::vector<double> z = r.timeseries.Column("z");
  ASSERT_FALSE(z.empty());
  EXPECT_NEAR(z.back(), 4.0, 0.05);
}

// ---- bad libraries: exit 2, the message naming the file, the key, the library and the symbol

struct BadCase {
  const char* name;
  std::string controller;  // the scenario's controller value
  std::string extra;       // more scenario lines
  const char* key;         // the key the message names
  std::string also;        // what else it must name
  const char* where;       // ":LINE:" or "" (refused before the flight: no line known)
};

std::ostream& operator<<(std::ostream& os, const BadCase& c) { return os << c.name; }

std::vector<BadCase> BadCases() {
  auto lib = [](const std::string& path) { return "{plugin: '" + path + "'}"; };
  return {
      {"missing_library", "{plugin: nosuch/liblaw.so}", "", "controller.plugin", "liblaw.so",
       ":2:"},
      {"not_a_library", lib("notlib.so"), "", "controller.plugin", "cannot load", ":2:"},
      {"wrong_version", lib(Bad("version")), "", "controller.plugin", "quadsim_law_abi_version",
       ":2:"},
      // a library built against an older header is refused too, not only a newer one
      {"older_version", lib(Bad("old")), "", "controller.plugin",
       "quadsim_law_abi_version() returned 0, this quadsim speaks version 1", ":2:"},
      {"missing_symbol", lib(Bad("symbol")), "", "controller.plugin", "'quadsim_law_commit'",
       ":2:"},
      {"bad_declaration", lib(Bad("params")), "", "controller.plugin", "quadsim_law_params",
       ":2:"},
      {"unknown_param", "{plugin: '" + Bad("nan_later") + "', params: {nosuch: 1}}", "",
       "controller.params.nosuch", "not a parameter", ":2:"},
      {"param_out_of_bounds", "{plugin: '" + Bad("nan_later") + "', params: {gain: 11}}", "",
       "controller.params.gain", "outside the bounds [0, 10]", ":2:"},
      {"param_not_a_number", "{plugin: '" + Bad("nan_later") + "', params: {gain: fast}}", "",
       "controller.params.gain", "", ":2:"},
      {"plugin_missing", "{params: {gain: 1}}", "", "controller.plugin", "required", ":2:"},
      {"gains_with_plugin", lib(Bad("nan_later")), "gains_override: {c_x: 1}\n",
       "gains_override", "controller.params", ":4:"},
      // issue 21 item 8: the refusal says exactly what to type (quoted: bash expands ~)
      {"switching_with_plugin", lib(Bad("nan_later")), "switching: {x: sat}\ngains: ~\n",
       "switching", "add --set 'switching=~'", ":4:"},
      // found after reading, at the first call: still the line of the key (issue 21 item 6)
      {"create_refuses", lib(Bad("create")), "", "controller", "quadsim_law_create", ":2:"},
      {"create_throws", lib(Bad("throw_create")), "", "controller",
       "libbad_law_throw_create.so': quadsim_law_create threw a C++ exception: gain table has 3 "
       "rows, expected 4",
       ""},
      {"nan_at_start", lib(Bad("nan_start")), "", "controller.plugin",
       "quadsim_law_compute returned a non-finite wrench", ":2:"},
  };
}

class BadLibrary : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadLibrary, IsRefusedWithExit2) {
  const BadCase& c = GetParam();
  TempDir tmp("quadsim_own_law");
  tmp.Write("notlib.so", "not an ELF file\n");
  tmp.Write("bad.yaml", "duration: 0.2\ncontroller: " + c.controller +
                            "\nvideo: {enabled: false}\n" + c.extra);
  const Result r = Quadsim("run bad.yaml --quiet --out out", tmp.path());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("bad.yaml" + std::string(c.where)), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("key '" + std::string(c.key) + "'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(c.also), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp.Path("out/metrics.json")));
}

INSTANTIATE_TEST_SUITE_P(Cases, BadLibrary, ::testing::ValuesIn(BadCases()),
                         [](const auto& info) { return std::string(info.param.name); });

// `quadsim run` of a 1 s flight of the bad law `kind` (it fails mid-flight) ends "diverged" with
// the outputs written (exit 0): the step starting at 0.049 s reaches t = 0.05 s at its last RK4
// stage, it is the step whose command failed, and the status time is its start. The reason
// names the library and contains `why`.
void ExpectDivergedMidFlight(const std::string& kind, const std::string& why) {
  TempDir tmp("quadsim_own_law");
  tmp.Write("law.yaml", "duration: 1\ncontroller: {plugin: '" + Bad(kind) +
                            "'}\nvideo: {enabled: false}\nfigures: {enabled: false}\n");
  const Result r = Quadsim("run law.yaml --quiet --out out", tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(tmp.Path("out/metrics.json"));
  const nlohmann::json m = nlohmann::json::parse(in);
  EXPECT_EQ(m["status"], "diverged");
  EXPECT_NEAR(m["status_time"].get<double>(), 0.049, 1e-9);
  const std::string reason = m["status_reason"];
  EXPECT_NE(reason.find("libbad_law_" + kind + ".so"), std::string::npos) << reason;
  EXPECT_NE(reason.find(why), std::string::npos) << reason;
  EXPECT_EQ(m["controller"], "bad");
}

// A non-finite command mid-flight is a result, the reason naming the symbol.
TEST(OwnLaw, NonFiniteCommandMidFlightEndsTheFlight) {
  ExpectDivergedMidFlight("nan_later", "quadsim_law_compute returned a non-finite");
}

// A C++ exception out of compute is caught at the ABI boundary, the reason naming the function
// and the message (before: the exception reached main, exit 1 "internal error", nothing
// written).
TEST(OwnLaw, ExceptionFromComputeMidFlightEndsTheFlightDiverged) {
  ExpectDivergedMidFlight("throw",
                          "quadsim_law_compute threw a C++ exception: matrix not invertible");
}

// ---- a law that crashes or never returns (it runs inside the process)

// A scenario of 1 s with the bad law `kind`, no video or figures.
std::string BadScenario(const TempDir& tmp, const std::string& kind) {
  return tmp.Write(kind + ".yaml", "duration: 1\ncontroller: {plugin: '" + Bad(kind) +
                                       "'}\nvideo: {enabled: false}\nfigures: {enabled: false}\n");
}

std::string ReadText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct CrashCase {
  const char* kind;
  const char* signal;  // as the message names it
  int signo;
};

class CrashingLaw : public ::testing::TestWithParam<CrashCase> {};

// quadsim run: the process says which library crashed, in which call and at which flight time,
// and its partial outputs go (the output folder too, which the run created); before, the
// process died with no word and left .quadsim-partial.* behind.
TEST_P(CrashingLaw, RunSaysWhichLibraryCallAndTimeAndRemovesItsStaging) {
  TempDir tmp("quadsim_own_law");
  BadScenario(tmp, GetParam().kind);
  const Result r =
      Quadsim("run " + std::string(GetParam().kind) + ".yaml --quiet --out out", tmp.path());
  // the process ends by the signal (the shell's status 128 + it), after its report
  EXPECT_EQ(r.exit_code, 128 + GetParam().signo) << r.output;
  // the law's stages reach t = 0.05 s at the last RK4 stage of the step from 0.049 s
  EXPECT_NE(r.output.find("quadsim: control law library '" + Bad(GetParam().kind) +
                          "' crashed (" + GetParam().signal +
                          ") in quadsim_law_compute at t = 0.05 s; partial outputs removed"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(tmp.Path("out"))) << "the staging folder or the new --out stayed";
}

// A study: the crash costs its flight, not the campaign (flights of a library law fly in a
// forked child, apps/study/isolated_flight.h); runs.csv says why, with the flight time.
TEST_P(CrashingLaw, CostsASweepOnlyItsFlight) {
  TempDir tmp("quadsim_own_law");
  BadScenario(tmp, GetParam().kind);
  tmp.Write("sweep.yaml", "base: " + std::string(GetParam().kind) +
                              ".yaml\nplant: analytic\nfigures: false\ngrid: {mass: [1.5, 2]}\n");
  const Result r = Quadsim("sweep sweep.yaml --quiet --threads 2 --out sw", tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string runs = ReadText(tmp.Path("sw/runs.csv"));
  std::stringstream lines(runs);
  std::string header, line;
  std::getline(lines, header);
  int rows = 0;
  while (std::getline(lines, line)) {
    ++rows;
    EXPECT_NE(line.find(",error,0.05,"), std::string::npos) << line;
    EXPECT_NE(line.find("crashed (" + std::string(GetParam().signal) +
                        ") in quadsim_law_compute at t = 0.05 s"),
              std::string::npos)
        << line;
    EXPECT_NE(line.find("libbad_law_" + std::string(GetParam().kind) + ".so"),
              std::string::npos)
        << line;
  }
  EXPECT_EQ(rows, 2) << runs;
}

INSTANTIATE_TEST_SUITE_P(Signals, CrashingLaw,
                         ::testing::Values(CrashCase{"segv", "SIGSEGV, segmentation fault", SIGSEGV},
                                           CrashCase{"abort", "SIGABRT, abort", SIGABRT}),
                         [](const auto& info) { return std::string(info.param.kind); });

// A compute that never returns: `run` stops at the call's time limit naming the library, the
// call and the flight time it is stuck at (exit 1, staging removed); a sweep's flight ends
// "error" at it and the others fly on.
TEST(OwnLaw, ACallThatNeverReturnsIsStoppedByTheTimeLimit) {
  TempDir tmp("quadsim_own_law");
  BadScenario(tmp, "hang");
  Result r = Quadsim("run hang.yaml --quiet --time-limit 1 --out out", tmp.path());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("control law library '" + Bad("hang") +
                          "': quadsim_law_compute did not return within its time limit of 1 s "
                          "wall (--time-limit), at t = 0.05 s; partial outputs removed"),
            std::string::npos)
      << r.output;
  EXPECT_FALSE(fs::exists(tmp.Path("out")));

  tmp.Write("base.yaml", "duration: 0.5\ncontroller: {plugin: '" + kSta +
                             "'}\nvideo: {enabled: false}\nfigures: {enabled: false}\n");
  tmp.Write("sweep.yaml",
            "base: base.yaml\nplant: analytic\nfigures: false\n"
            "grid: {\"controller.plugin\": ['" + kSta + "', '" + Bad("hang") + "']}\n");
  r = Quadsim("sweep sweep.yaml --quiet --threads 2 --time-limit 1 --out sw", tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string runs = ReadText(tmp.Path("sw/runs.csv"));
  EXPECT_NE(runs.find(",sta,"), std::string::npos) << runs;
  EXPECT_NE(runs.find(",ok,"), std::string::npos) << runs;
  EXPECT_NE(runs.find("quadsim_law_compute did not return within its time limit of 1 s wall"),
            std::string::npos)
      << runs;
}

// A flight in a forked child is the same flight: every field of the Flight (metrics, status,
// trace) bit for bit as in the process, on both plants, for a good law and for one that ends
// "diverged" mid-flight (tolerance none: the child runs the same code on the same inputs).
TEST(OwnLaw, AnIsolatedFlightIsBitForBitTheFlightInTheProcess) {
  for (const std::string& lib : {kSta, Bad("nan_later")}) {
    for (StudyPlant plant : {StudyPlant::kAnalytic, StudyPlant::kMujoco}) {
      const Scenario s = LoadScenario(kSource + "/apps/scenarios/circle.yaml",
                       {"controller={plugin: '" + lib + "'}", "switching=~", "duration=1",
                        "video.enabled=false", "figures.enabled=false"});
      FlyOptions o;
      o.plant = plant;
      o.trace_dt = 0.01;
      o.isolation = FlyOptions::Isolation::kNone;
      Flight in = Fly(s, o);
      o.isolation = FlyOptions::Isolation::kAll;
      Flight out = Fly(s, o);
      EXPECT_EQ(in.status, out.status) << lib;
      EXPECT_EQ(in.status_reason, out.status_reason) << lib;
      // the good law flies the second with a trace row every 10 ms; the NaN law ends at 0.049 s
      EXPECT_GT(out.trace.rows(), lib == kSta ? 100u : 4u);
      in.wall_time = out.wall_time = 0.0;  // the one field that is not a result
      EXPECT_EQ(EncodeFlight(in), EncodeFlight(out)) << lib << " on " << ToString(plant);
      Flight back;
      ASSERT_TRUE(DecodeFlight(EncodeFlight(out), &back));
      EXPECT_EQ(EncodeFlight(back), EncodeFlight(out));
    }
  }
}

// A sweep of a library law (isolated flights) gives the same runs.csv on 1 and 2 threads.
TEST(OwnLaw, AnIsolatedSweepIsTheSameOnOneAndTwoThreads) {
  TempDir tmp("quadsim_own_law");
  tmp.Write("base.yaml", "duration: 1\ncontroller: {plugin: '" + kSta +
                             "'}\nvideo: {enabled: false}\nfigures: {enabled: false}\n");
  tmp.Write("sweep.yaml", "base: base.yaml\nplant: mujoco\nfigures: false\n"
                          "grid: {mass: [1.5, 2, 2.5]}\n");
  ASSERT_EQ(Quadsim("sweep sweep.yaml -q --threads 1 --out one", tmp.path()).exit_code, 0);
  ASSERT_EQ(Quadsim("sweep sweep.yaml -q --threads 2 --out two", tmp.path()).exit_code, 0);
  const std::string one = ReadText(tmp.Path("one/runs.csv"));
  EXPECT_EQ(one, ReadText(tmp.Path("two/runs.csv")));
  EXPECT_NE(one.find(",sta,"), std::string::npos) << one;
}

// ---- studies

const char* kTune =
    "controller: {plugin: '%s'}\ntune: [k1_z, k2_z]\npso: {swarm: 4, iterations: 2, seed: 3}\n"
    "verify: false\nduration: 3\nscenarios:\n  - {file: '%s'}\n";

std::string TuneText(const std::string& lib) {
  char buf[2048];
  std::snprintf(buf, sizeof buf, kTune, lib.c_str(),
                (kSource + "/apps/scenarios/setpoint.yaml").c_str());
  return buf;
}

TEST(OwnLaw, TuneSearchesTheDeclaredParametersIdenticallyOnOneAndTwoThreads) {
  const TuneSpec spec = ParseTuneSpec(TuneText(kSta), "tune.yaml", ".");
  ASSERT_TRUE(spec.law_library);
  EXPECT_EQ(spec.names, (std::vector<std::string>{"k1_z", "k2_z"}));
  // the declared bounds (apps/laws/super_twisting/sta_law.cc)
  EXPECT_EQ(spec.pso.lower[0], 0.0);
  EXPECT_EQ(spec.pso.upper[0], 100.0);
  const TuneResult one = RunTune(spec, 1), two = RunTune(spec, 2);
  EXPECT_EQ(one.pso.best, two.pso.best);
  EXPECT_EQ(one.best_eval.cost, two.best_eval.cost);
  EXPECT_EQ(one.best_params, two.best_params);
  EXPECT_LE(one.best_eval.cost, one.start_eval.cost);
  for (int i = 0; i < 2; ++i) {
    EXPECT_GE(one.pso.best[i], 0.0);
    EXPECT_LE(one.pso.best[i], 100.0);
  }
  EXPECT_NE(GainsFileText(spec, one).find("plugin: '" + kSta + "'"), std::string::npos);
}

// Issue 21 item 8: gains.yaml named the library as loaded (relative to where tune ran), so the
// file did not work from its own folder. GIVEN a tune of a library law into --out deep/out
// (from another working folder) THEN gains.yaml's plugin path is relative and, resolved
// against gains.yaml's folder, is the library; a scenario there flies it.
TEST(OwnLaw, TuneWritesTheLibraryPathRelativeToTheGainsFile) {
  TempDir tmp("quadsim_own_law");
  const std::string tune = tmp.Write("studies/tune.yaml", TuneText(kSta));
  Result r = Quadsim("tune studies/tune.yaml --quiet --out deep/out", tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const YAML::Node gains = YAML::LoadFile(tmp.Path("deep/out/gains.yaml"));
  const std::string plugin = gains["controller"]["plugin"].as<std::string>();
  EXPECT_FALSE(fs::path(plugin).is_absolute()) << plugin;
  EXPECT_EQ(fs::weakly_canonical(fs::path(tmp.Path("deep/out")) / plugin),
            fs::weakly_canonical(kSta)) << plugin;
  // the tuned controller block, as the file's comment says, in a scenario beside it
  std::ofstream(tmp.Path("deep/out/flight.yaml"))
      << "duration: 0.5\nvideo: {enabled: false}\nfigures: false\n"
      << "controller: {plugin: '" << plugin << "'}\n";
  r = Quadsim("run deep/out/flight.yaml --quiet --out fly", tmp.path());
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(OwnLaw, TuneRefusesAParameterTheLawDoesNotDeclare) {
  std::string text = TuneText(kSta);
  text.replace(text.find("k2_z"), 4, "c_x");
  try {
    ParseTuneSpec(text, "tune.yaml", ".");
    FAIL() << "accepted";
  } catch (const ScenarioError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("tune.yaml:2:"), std::string::npos) << m;
    EXPECT_NE(m.find("'c_x' is not a parameter of sta"), std::string::npos) << m;
  }
}

TEST(OwnLaw, CompareAndSweepFlyALoadedLaw) {
  TempDir tmp("quadsim_own_law");
  Result r = Quadsim("compare --plant analytic --duration 2 --heavy-mass 0 --quiet --threads 2"
                     " --out out --law " + Q(kSta + ",k1_z=4.5"),
                     tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(tmp.Path("out/compare.csv"));
  std::stringstream csv;
  csv << in.rdbuf();
  EXPECT_NE(csv.str().find("\nSTA,sta,1.5,analytic,every RK4 stage,"), std::string::npos)
      << csv.str();
  EXPECT_NE(csv.str().find("\nSTA (hold),sta,1.5,analytic,zero-order hold,"), std::string::npos);
  r = Quadsim("compare --law " + Q(kSta + ",nosuch=1") + " --out out2", tmp.path());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("key '--law'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("'nosuch' is not a parameter"), std::string::npos) << r.output;

  tmp.Write("base.yaml", "duration: 1\ncontroller: {plugin: '" + kSta +
                             "'}\nvideo: {enabled: false}\nfigures: {enabled: false}\n");
  tmp.Write("sweep.yaml", "base: base.yaml\nplant: analytic\nfigures: false\n"
                          "grid: {mass: [1.5, 2]}\n");
  r = Quadsim("sweep sweep.yaml --quiet --out sw", tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream runs(tmp.Path("sw/runs.csv"));
  std::stringstream rs;
  rs << runs.rdbuf();
  EXPECT_NE(rs.str().find(",sta,"), std::string::npos) << rs.str();
}

}  // namespace
}  // namespace quadsim
