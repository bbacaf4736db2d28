// Bad input, as a hostile user gives it (issue 9): every case runs the built `quadsim` binary as a
// child process and asserts exit status 2, a message naming the file, the line and the key, no
// raw terminal control byte echoed, and nothing written into --out. One table of cases; the
// few checks that are not "exit 2" (documented-valid inputs that must run) follow it.
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/io/scenario.h"
#include "apps/study/study_sweep.h"
#include "tests/apps/test_util.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

const std::string kSource = QUADSIM_SOURCE_DIR;

using testing_util::Q;
using testing_util::Quadsim;
using testing_util::Result;

class TempDir : public testing_util::TempDir {
 public:
  TempDir() : testing_util::TempDir("quadsim_test_bad_input") {}
};

// A tiny valid sweep and tune around a file `scn.yaml` in the same folder.
const char* kScenario = "duration: 0.2\nvideo: {enabled: false}\nfigures: {enabled: false}\n";
const char* kSweepHead = "base: scn.yaml\nplant: analytic\nfigures: false\n";
const char* kTuneHead =
    "controller: bsmc\ntune: [c_x]\npso: {swarm: 2, iterations: 1}\nverify: false\n"
    "scenarios:\n  - {file: scn.yaml}\n";

struct Case {
  const char* name;
  const char* command;  // run | sweep | tune | compare
  // The file given to the command ("bad.yaml"): its text. For compare: unused.
  std::string text;
  // Extra files in the same folder: "name=text" pairs; text "@fifo" makes a named pipe.
  std::vector<std::string> files;
  std::string extra;  // extra arguments
  const char* file;   // the file the message must name (relative to the folder; "" = bad.yaml)
  const char* where;  // ":LINE:" (or ": --set ...")
  const char* key;    // the key the message must name
  const char* also;   // another substring of the message ("" = none)
};

std::ostream& operator<<(std::ostream& os, const Case& c) { return os << c.name; }

std::string Big(std::size_t bytes) {
  std::string s = "duration: 1\n";
  while (s.size() < bytes) s += "# padding padding padding padding padding padding padding\n";
  return s;
}

std::string Sweep(const std::string& rest) { return std::string(kSweepHead) + rest; }
std::string Tune(const std::string& rest) { return std::string(kTuneHead) + rest; }
const std::string kScn = std::string("scn.yaml=") + kScenario;

// Ten nested anchors of nine aliases each (issue 21 item 1): 421 bytes, 9^10 nodes expanded.
// The key check walked every alias as if expanded and spun for ever (each case below is killed
// after 60 s by Quadsim(), so a hang fails it); an alias inside its own anchor crashed.
std::string AliasBomb(const std::string& indent = "") {
  std::string s = indent + "a: &a [x, x, x, x, x, x, x, x, x]\n";
  for (char c = 'b'; c <= 'j'; ++c) {
    s += indent + c + ": &" + c + " [";
    for (int i = 0; i < 9; ++i) s += std::string(i ? ", " : "") + "*" + char(c - 1);
    s += "]\n";
  }
  return s;
}
// The same as one flow map, for --set and one-line values.
std::string AliasBombFlow() {
  std::string s = "{a: &a [x, x, x, x, x, x, x, x, x]";
  for (char c = 'b'; c <= 'j'; ++c) {
    s += std::string(", ") + c + ": &" + c + " [";
    for (int i = 0; i < 9; ++i) s += std::string(i ? ", " : "") + "*" + char(c - 1);
    s += "]";
  }
  return s + "}";
}

const char* kIncludeModel =
    "<mujoco model=\"inc\">\n  <include file=\"part.xml\"/>\n  <worldbody/>\n</mujoco>\n";

std::vector<Case> Cases() {
  std::vector<Case> c = {
      // ---- scenario files: the contract as it stood
      {"unknown_key", "run", "duration: 1\nspeed: 3\n", {}, "", "", ":2:", "speed", ""},
      {"wrong_type", "run", "duration: 1\nvideo: {fps: fast}\n", {}, "", "", ":2:", "video.fps", ""},
      {"dt_out_of_range", "run", "dt: 1\n", {}, "", "", ":1:", "dt", ""},
      {"missing_model", "run", "model: missing.xml\n", {}, "", "", ":1:", "model", "missing.xml"},
      {"missing_gains", "run", "duration: 1\n\ngains: nogains.yaml\n", {}, "", "", ":3:", "gains", ""},
      {"bad_set_value", "run", kScenario, {}, "--set mass=heavy", "", ": --set mass=heavy", "mass", ""},
      {"bad_set_key", "run", kScenario, {}, "--set nosuchkey=1", "", ": --set nosuchkey=1",
       "nosuchkey", ""},
      {"syntax", "run", "duration: 1\nvideo: [1, 2\n", {}, "", "", ":3:", "(syntax)", ""},
      {"top_level_list", "run", "- 1\n- 2\n", {}, "", "", ":1:", "(top level)", ""},
      {"unknown_trajectory", "run", "trajectory: {type: square}\n", {}, "", "", ":1:",
       "trajectory.type", "square"},
      {"negative_mass", "run", "mass: -1\n", {}, "", "", ":1:", "mass", ""},
      {"odd_width", "run", "video:\n  width: 641\n", {}, "", "", ":2:", "video.width", "even"},
      {"theta_limit", "run", "initial: {euler: [0, 2, 0]}\n", {}, "", "", ":1:", "initial.euler", ""},
      // a start below the ground (Z = 0 on both plants) would end "crashed" at t = 0
      {"below_ground", "run", "duration: 1\ninitial:\n  position: [0, 0, -0.06]\n", {}, "", "",
       ":3:", "initial.position", "below the ground"},
      {"below_ground_set", "run", "duration: 1\n", {}, "--set initial.position=[0,0,-0.01]", "",
       ": --set initial.position=[0,0,-0.01]", "initial.position", "below the ground"},
      {"steps_decreasing", "run",
       "wind:\n  type: steps\n  steps:\n    - {t: 1, value: [0, 0, 1]}\n    - {t: 0.5, value: [0, 0, 1]}\n",
       {}, "", "", ":5:", "wind.steps[1].t", "increase"},
      {"too_many_steps", "run", "duration: 36000\ndt: 1e-6\n", {}, "", "", ":", "duration", "1e8"},
      // 1e7 s-steps logged at every step: 1e7 rows (3.8 GB) would be held in memory
      {"series_too_long_rate", "run", "duration: 10000\nlog: {rate: 1000}\n", {}, "", "", ":2:",
       "log.rate", "5000000"},
      {"series_too_long_duration", "run", "duration: 10000\n", {}, "", "", ":1:", "duration",
       "rows of timeseries.csv"},
      // ---- keys that are not plain strings (heap use-after-free before)
      {"empty_flow_entry", "run", "duration: 1\ntrajectory: {type: circle, , radius: 1}\n", {}, "",
       "", ":2:", "trajectory.~", "plain name"},
      {"stray_colon_line", "run", "duration: 1\n: 3\n", {}, "", "", ":2:", "~", "plain name"},
      {"null_key", "run", "duration: 1\n~: 1\n", {}, "", "", ":2:", "~", "plain name"},
      {"list_key", "run", "duration: 1\n[a]: 1\n", {}, "", "", ":2:", "[a]", "plain name"},
      {"map_key", "run", "duration: 1\n{a: 1}: 2\n", {}, "", "", ":2:", "{a: 1}", "plain name"},
      {"list_key_in_gains_override", "run", "gains_override:\n  [k_x]: 1\n", {}, "", "", ":2:",
       "gains_override.[k_x]", "plain name"},
      {"null_key_in_trajectory", "run", "trajectory:\n  type: circle\n  ~: 2\n", {}, "", "", ":3:",
       "trajectory.~", "plain name"},
      {"list_key_in_switching", "run", "switching:\n  [x]: sat\n", {}, "", "", ":2:",
       "switching.[x]", "plain name"},
      {"null_key_in_wind", "run", "wind: {type: gust, ~: 1}\n", {}, "", "", ":1:", "wind.~",
       "plain name"},
      {"list_key_in_set", "run", kScenario, {}, "--set 'video={[a]: 1}'", "", ": --set", "video",
       "plain name"},
      // ---- duplicate keys (the value echoed was not the value flown)
      {"duplicate_top", "run", "duration: 1\nmass: 2\nduration: 2\n", {}, "", "", ":3:", "duration",
       "line 1"},
      {"duplicate_nested", "run", "video:\n  fps: 10\n  fps: 20\n", {}, "", "", ":3:", "video.fps",
       "line 2"},
      {"duplicate_flow", "run", "trajectory: {type: circle, radius: 1, radius: 2}\n", {}, "", "",
       ":1:", "trajectory.radius", "duplicate"},
      // ---- limits
      {"file_too_large", "run", Big(1100000), {}, "", "", ":0:", "(file)", "1 MB"},
      {"deep_nesting", "run", "a: " + std::string(2000, '[') + std::string(2000, ']') + "\n", {},
       "", "", ":1:", "", ""},
      // ---- issue 21 item 1: aliases are visited once and bounded as expanded (9^7 > 1e6 at g)
      {"alias_bomb", "run", "duration: 1\nx:\n" + AliasBomb("  "), {}, "", "", ":9:", "x.g",
       "aliases"},
      {"alias_bomb_set", "run", kScenario, {}, "--set " + Q("x=" + AliasBombFlow()), "",
       ": --set x=", "x.g", "aliases"},
      {"alias_bomb_in_a_known_key", "run", "trajectory:\n  type: circle\n  radius:\n" +
       AliasBomb("    "), {}, "", "", ":10:", "trajectory.radius.g", "1000000 nodes"},
      {"alias_cycle", "run", "duration: 1\nx: &x [1, *x]\n", {}, "", "", ":2:", "x[1]", "endless"},
      {"alias_cycle_map", "run", "duration: 1\nx: &x {y: *x}\n", {}, "", "", ":2:", "x.y",
       "endless"},
      {"sweep_alias_bomb", "sweep", Sweep("set:\n" + AliasBomb("  ")), {kScn}, "", "", ":11:",
       "set.g", "aliases"},
      {"sweep_base_alias_bomb", "sweep", Sweep(""), {"scn.yaml=duration: 1\n" + AliasBomb()}, "",
       "scn.yaml", ":8:", "g", "aliases"},
      {"sweep_alias_bomb_set", "sweep", Sweep(""), {kScn}, "--set " + Q("x=" + AliasBombFlow()),
       "", ": --set x=", "x.g", "aliases"},
      {"tune_alias_bomb", "tune", Tune("x:\n" + AliasBomb("  ")), {kScn}, "", "", ":14:", "x.g",
       "aliases"},
      {"gains_alias_bomb", "run", "gains: g.yaml\n", {"g.yaml=" + AliasBomb()}, "", "g.yaml",
       ":7:", "g", "aliases"},
      // ---- issue 21 item 6: refusals found after reading still name the key's line
      {"mismatch_not_rigid", "run", "duration: 1\n\nmismatch: {inertia: [5, 1, 1]}\n", {}, "", "",
       ":3:", "mismatch", "rigid"},
      {"mismatch_not_rigid_sweep", "sweep", Sweep("grid: {\"mismatch.inertia\": [[5, 1, 1]]}\n"),
       {kScn}, "", "", ":4:", "grid.mismatch.inertia[0]", "key 'mismatch'"},
      {"model_refused_by_the_loader", "run", "duration: 1\nmodel: m.xml\n",
       {"m.xml=<mujoco model=\"m\"><worldbody/></mujoco>\n"}, "", "", ":2:", "model", ""},
      // ---- issue 21 item 6: messages that say what to do
      {"unknown_key_did_you_mean", "run", "durration: 1\n", {}, "", "", ":1:", "durration",
       "did you mean 'duration'?"},
      {"unknown_key_of_the_top_level", "run", "duration: 1\nvideo: {enabled: false, dt: 3}\n", {},
       "", "", ":2:", "video.dt", "'dt' is a key of the top level, not of 'video'"},
      {"unknown_key_of_a_nested_map", "run", "duration: 1\nfps: 10\nvideo: {enabled: false}\n",
       {}, "", "", ":2:", "fps", "'fps' is a key of 'video' (video.fps)"},
      {"gains_override_empty_unknown", "run", "gains_override: {k_q: }\n", {}, "", "", ":1:",
       "gains_override.k_q", "unknown gain key 'k_q'"},
      {"gains_override_empty_known", "run", "gains_override:\n  c_x:\n", {}, "", "", ":2:",
       "gains_override.c_x", "has no value"},
      {"syntax_tab", "run", "duration: 1\nvideo:\n\tfps: 10\n", {}, "", "", ":", "(syntax)",
       "line 3 is indented with a tab character"},
      {"syntax_unclosed_flow", "run", "duration: 1\ngains_override: {c_x: 1\n", {}, "", "", ":",
       "(syntax)", "opened on this line or before it is not closed"},
      {"gains_override_empty_enum", "run", "gains_override:\n  differentiator:\n", {}, "", "",
       ":2:", "gains_override.differentiator", "has no value"},
      {"syntax_indentation", "run", "video:\n  fps: 10\n width: 640\n", {}, "", "", ":", "(syntax)",
       "indentation of line"},
      {"missing_model_says_where", "run", "model: missing.xml\n", {}, "", "", ":1:", "model",
       "looked for /"},
      {"set_model_relative_to_the_working_folder", "run", kScenario, {},
       "--set model=nosuch/m.xml", "", ": --set model=nosuch/m.xml", "model",
       "relative to the working folder"},
      // ---- terminal control bytes from the input are escaped, never echoed raw
      {"escape_in_key", "run", "dura\x1b[31mtion: 1\n", {}, "", "", ":1:", "dura\\x1b[31mtion", ""},
      {"escape_in_value", "run", "controller: \"\x1b]0;owned\x07\"\n", {}, "", "", ":1:",
       "controller", "\\x1b]0;owned\\x07"},
      {"c1_in_value", "run", "integrator: \"a\xc2\x9b" "31m\"\n", {}, "", "", ":1:", "integrator",
       "\\xc2\\x9b"},
      // ---- names that would write outside --out
      {"name_dotdot", "run", "name: ..\n", {}, "", "", ":1:", "name", ""},
      {"name_dot", "run", "name: .\n", {}, "", "", ":1:", "name", ""},
      {"name_slash", "run", "name: a/b\n", {}, "", "", ":1:", "name", ""},
      {"name_backslash", "run", "name: 'a\\b'\n", {}, "", "", ":1:", "name", ""},
      // ---- dt > duration flew zero steps and reported ok
      {"dt_above_duration", "run", "duration: 0.01\ndt: 0.02\n", {}, "", "", ":2:", "dt",
       "duration"},
      // ---- wind CSV errors name the csv key, the csv file and its line
      {"csv_missing", "run", "wind: {type: csv, csv: none.csv}\n", {}, "", "", ":1:", "wind.csv", ""},
      {"csv_bad_header", "run", "wind: {type: csv, csv: w.csv}\n", {"w.csv=time,x,y,z\n0,1,2,3\n"},
       "", "", ":1:", "wind.csv", "line 1"},
      {"csv_bad_row", "run", "wind:\n  type: csv\n  csv: w.csv\n", {"w.csv=t,dx,dy,dz\n0,1,2,3\n1,a,2,3\n"},
       "", "", ":3:", "wind.csv", "line 3"},
      {"csv_no_rows", "run", "wind: {type: csv, csv: w.csv}\n", {"w.csv=t,dx,dy,dz\n"}, "", "",
       ":1:", "wind.csv", "no data rows"},
      {"csv_time_decreasing", "run", "wind: {type: csv, csv: w.csv}\n",
       {"w.csv=t,dx,dy,dz\n1,0,0,0\n0,0,0,0\n"}, "", "", ":1:", "wind.csv", "line 3"},
      // ---- Dryden at its limits built a 1.6 GB table first
      {"gauss_markov_table_limit", "run",
       "duration: 36000\ndt: 0.05\nwind: {type: gauss_markov, sigma: [1, 1, 1], sample_dt: 1e-5}\n", {},
       "", "", ":3:", "wind.sample_dt", "4000000"},
      // ---- issue 12: the old first-order process is not Dryden; air (moving air) keys
      {"wind_dryden_renamed", "run", "wind: {type: dryden, sigma: [1, 1, 1]}\n", {}, "", "",
       ":1:", "wind.type", "gauss_markov"},
      {"air_dryden_without_length", "run", "air: {type: dryden, sigma: [1, 1, 1], airspeed: 5}\n",
       {}, "", "", ":1:", "air.length", "length scales"},
      {"air_dryden_without_airspeed", "run",
       "air: {type: dryden, sigma: [1, 1, 1], length: [20, 20, 3]}\n", {}, "", "", ":1:",
       "air.airspeed", "must be > 0"},
      {"air_unknown_type", "run", "air: {type: breeze}\n", {}, "", "", ":1:", "air.type",
       "breeze"},
      {"air_csv_header", "run", "air: {type: csv, csv: a.csv}\n", {"a.csv=t,dx,dy,dz\n0,1,2,3\n"},
       "", "", ":1:", "air.csv", "t,vx,vy,vz"},
      // ---- issue 11: rotor faults
      {"faults_not_a_list", "run", "faults: {rotor: 1, type: dead, at: 1}\n", {}, "", "", ":1:",
       "faults", "expected a list"},
      {"faults_rotor_out_of_range", "run", "faults:\n  - {rotor: 5, type: dead, at: 1}\n", {}, "",
       "", ":2:", "faults[0].rotor", ""},
      {"faults_eta_above_one", "run", "faults:\n  - {rotor: 1, type: loss, at: 1, eta: 1.5}\n", {},
       "", "", ":2:", "faults[0].eta", ""},
      {"faults_loss_without_eta", "run", "faults:\n  - {rotor: 1, type: loss, at: 1}\n", {}, "",
       "", ":2:", "faults[0].eta", "required"},
      {"faults_eta_on_a_dead_rotor", "run",
       "faults:\n  - {rotor: 1, type: dead, at: 1, eta: 0.5}\n", {}, "", "", ":2:",
       "faults[0].eta", "only for type loss"},
      {"faults_stuck_and_dead", "run",
       "faults:\n  - {rotor: 2, type: stuck, at: 1}\n  - {rotor: 2, type: dead, at: 2}\n", {}, "",
       "", ":3:", "faults[1].rotor", "both stuck and dead"},
      {"faults_two_losses", "run",
       "faults:\n  - {rotor: 3, type: loss, at: 1, eta: 0.5}\n"
       "  - {rotor: 3, type: loss, at: 2, eta: 0.2}\n", {}, "", "", ":3:", "faults[1].rotor",
       "two loss faults"},
      {"faults_negative_time", "run", "faults:\n  - {rotor: 1, type: dead, at: -1}\n", {}, "", "",
       ":2:", "faults[0].at", ""},
      {"faults_negative_ramp", "run",
       "faults:\n  - {rotor: 1, type: loss, at: 1, eta: 0.5, ramp: -1}\n", {}, "", "", ":2:",
       "faults[0].ramp", ""},
      {"faults_unknown_type", "run", "faults:\n  - {rotor: 1, type: broken, at: 1}\n", {}, "", "",
       ":2:", "faults[0].type", "broken"},
      {"faults_missing_time", "run", "faults:\n  - {rotor: 1, type: dead}\n", {}, "", "", ":2:",
       "faults[0].at", "required"},
      {"faults_unknown_key", "run", "faults:\n  - {rotor: 1, type: dead, at: 1, when: 2}\n", {},
       "", "", ":2:", "faults[0].when", ""},
      // ---- named pipes (hung forever) and other non-regular files
      {"fifo_gains", "run", "gains: g.yaml\n", {"g.yaml=@fifo"}, "", "", ":1:", "gains",
       "not a regular file"},
      {"fifo_csv", "run", "wind: {type: csv, csv: w.csv}\n", {"w.csv=@fifo"}, "", "", ":1:",
       "wind.csv", "not a regular file"},
      {"fifo_model", "run", "model: m.xml\n", {"m.xml=@fifo"}, "", "", ":1:", "model",
       "not a regular file"},
      {"folder_model", "run", "model: .\n", {}, "", "", ":1:", "model", "not a regular file"},
      {"fifo_include", "run", "model: m.xml\n", {std::string("m.xml=") + kIncludeModel, "part.xml=@fifo"},
       "", "", ":1:", "model", "part.xml"},
      {"missing_include", "run", "model: m.xml\n", {std::string("m.xml=") + kIncludeModel}, "", "",
       ":1:", "model", "part.xml"},
      // ---- gains files (read by the one input reader: file, line and key of the gains file)
      {"gains_unknown_gain", "run", "gains: g.yaml\n", {"g.yaml=controller: bsmc\nc_q: 3\n"}, "",
       "g.yaml", ":2:", "c_q", ""},
      {"gains_bad_value", "run", "gains: g.yaml\n", {"g.yaml=controller: bsmc\n\nc_x: fast\n"}, "",
       "g.yaml", ":3:", "c_x", ""},
      {"gains_duplicate", "run", "gains: g.yaml\n", {"g.yaml=c_x: 1\nc_x: 2\n"}, "", "g.yaml", ":2:",
       "c_x", "line 1"},
      {"gains_list_key", "run", "gains: g.yaml\n", {"g.yaml=[c_x]: 1\n"}, "", "g.yaml", ":1:",
       "[c_x]", "plain name"},
      {"gains_syntax", "run", "gains: g.yaml\n", {"g.yaml=c_x: [1\n"}, "", "g.yaml", ":2:",
       "(syntax)", ""},
      {"gains_other_law", "run", "controller: smc\ngains: g.yaml\n", {"g.yaml=controller: bsc\n"},
       "", "", ":2:", "gains", "bsc"},
      {"gains_nested", "run", "gains: g.yaml\n", {"g.yaml=c_x: {a: 1}\n"}, "", "g.yaml", ":1:",
       "c_x", ""},
      // ---- scenario file itself
      {"fifo_scenario", "run", "@fifo", {}, "", "", ":0:", "(file)", "not a regular file"},
      // ---- sweep files
      {"sweep_unknown_key", "sweep", Sweep("speed: 1\n"), {kScn}, "", "", ":4:", "speed", ""},
      {"sweep_missing_base", "sweep", "plant: analytic\n", {}, "", "", ":1:", "base", "required"},
      {"sweep_fifo_base", "sweep", Sweep(""), {"scn.yaml=@fifo"}, "", "", ":1:", "base",
       "not a regular file"},
      {"sweep_fifo_file", "sweep", "@fifo", {}, "", "", ":0:", "(file)", "not a regular file"},
      {"sweep_grid_limit", "sweep",
       Sweep("grid:\n  mass: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20]\n"
             "  seed: [" + [] { std::string s; for (int i = 0; i < 6000; ++i) s += (i ? ", " : "") + std::to_string(i); return s; }() + "]\n"),
       {kScn}, "", "", ":5:", "grid", "100000"},
      {"sweep_null_key_in_set", "sweep", "base: scn.yaml\nset: {~: 1}\n", {kScn}, "", "", ":2:",
       "set.~", "plain name"},
      {"sweep_list_key_in_grid", "sweep", Sweep("grid:\n  [mass]: [1]\n"), {kScn}, "", "", ":5:",
       "grid.[mass]", "plain name"},
      {"sweep_list_key_in_wind", "sweep", Sweep("grid:\n  wind:\n    - {type: gust, [a]: 1}\n"),
       {kScn}, "", "", ":6:", "grid.wind[0].[a]", "plain name"},
      {"sweep_null_key_in_controller", "sweep",
       Sweep("grid:\n  controller:\n    - {controller: smc, ~: 1}\n"), {kScn}, "", "", ":6:",
       "grid.controller[0].~", "plain name"},
      {"sweep_duplicate", "sweep", Sweep("plant: mujoco\n"), {kScn}, "", "", ":4:", "plant",
       "line 2"},
      {"sweep_too_large", "sweep", Big(1100000), {kScn}, "", "", ":0:", "(file)", "1 MB"},
      {"sweep_escape", "sweep", Sweep("pla\x1bnt: 1\n"), {kScn}, "", "", ":4:", "pla\\x1bnt", ""},
      {"sweep_bad_mass", "sweep", Sweep("grid: {mass: [1, -2]}\n"), {kScn}, "", "", ":4:",
       "grid.mass[1]", "> 0"},
      {"sweep_envelope_order", "sweep", Sweep("envelope: {min: 5, max: 1}\n"), {kScn}, "", "",
       ":4:", "envelope.max", ""},
      {"sweep_bad_set", "sweep", Sweep(""), {kScn}, "--set plant=matlab", "", ": --set plant=matlab",
       "plant", ""},
      {"sweep_base_bad_key", "sweep", Sweep(""), {"scn.yaml=duration: 1\nspeed: 2\n"}, "", "scn.yaml",
       ":2:", "speed", ""},
      // ---- tune files
      {"tune_unknown_key", "tune", Tune("swarm_size: 3\n"), {kScn}, "", "", ":7:", "swarm_size", ""},
      {"tune_missing_scenario", "tune", "controller: bsmc\nscenarios:\n  - {file: none.yaml}\n", {},
       "", "", ":3:", "scenarios[0].file", "none.yaml"},
      {"tune_list_key_in_gains_override", "tune", Tune("gains_override: {[c_x]: 1}\n"), {kScn}, "",
       "", ":7:", "gains_override.[c_x]", "plain name"},
      {"tune_null_key_in_bounds_override", "tune", Tune("bounds_override:\n  ~: [0, 1]\n"), {kScn},
       "", "", ":8:", "bounds_override.~", "plain name"},
      {"tune_list_key_in_set", "tune",
       "controller: bsmc\nscenarios:\n  - file: scn.yaml\n    set: {[a]: 1}\n", {kScn}, "", "",
       ":4:", "scenarios[0].set.[a]", "plain name"},
      {"tune_duplicate", "tune", Tune("controller: smc\n"), {kScn}, "", "", ":7:", "controller",
       "line 1"},
      {"tune_fifo_file", "tune", "@fifo", {}, "", "", ":0:", "(file)", "not a regular file"},
      {"tune_fifo_gains", "tune", Tune("gains: g.yaml\n"), {kScn, "g.yaml=@fifo"}, "", "", ":7:",
       "gains", "not a regular file"},
      {"tune_fifo_scenario", "tune", Tune(""), {"scn.yaml=@fifo"}, "", "", ":6:",
       "scenarios[0].file", "not a regular file"},
      {"tune_gains_file_bad", "tune", Tune("gains: g.yaml\n"), {kScn, "g.yaml=c_q: 1\n"}, "",
       "g.yaml", ":1:", "c_q", ""},
      {"tune_bounds", "tune", Tune("bounds: [-1, 10]\n"), {kScn}, "", "", ":7:", "bounds", ">= 0"},
      // ---- compare: files given as options
      {"compare_gains_fifo", "compare", "", {"g.yaml=@fifo"}, "--gains-smc g.yaml", "g.yaml", "",
       "--gains-smc", "not a regular file"},
      {"compare_gains_bad", "compare", "", {"g.yaml=controller: smc\nk_q: 1\n"},
       "--gains-smc g.yaml", "g.yaml", ":2:", "k_q", ""},
      {"compare_zoom_outside", "compare", "", {}, "--zoom 10,10.1", "compare", "", "--zoom",
       "outside the run"},
      {"compare_scenario_bad", "compare", "", {"s.yaml=speed: 1\n"}, "--scenario s.yaml", "s.yaml",
       ":1:", "speed", ""},
  };
  return c;
}

class BadInput : public ::testing::TestWithParam<Case> {};

TEST_P(BadInput, ExitsTwoNamingFileLineAndKeyAndWritesNothing) {
  const Case& c = GetParam();
  TempDir tmp;
  for (const std::string& f : c.files) {
    const auto eq = f.find('=');
    const std::string name = f.substr(0, eq), text = f.substr(eq + 1);
    if (text == "@fifo") {
      ASSERT_EQ(::mkfifo(tmp.Path(name).c_str(), 0600), 0);
    } else {
      tmp.Write(name, text);
    }
  }
  const std::string cmd = c.command;
  std::string args = cmd;
  if (cmd != "compare") {
    if (c.text == "@fifo") {
      ASSERT_EQ(::mkfifo(tmp.Path("bad.yaml").c_str(), 0600), 0);
    } else {
      tmp.Write("bad.yaml", c.text);
    }
    args += " bad.yaml";
  }
  args += " --out out --quiet";
  if (cmd == "run") args += " --no-video";
  if (cmd == "compare") args += " --plant analytic --no-hold --duration 0.5";
  args += std::string(" ") + c.extra;
  const Result r = Quadsim(args, tmp.path());
  const std::string file = std::string(c.file).empty() ? "bad.yaml" : c.file;
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(file), std::string::npos) << "file " << file << " not named: " << r.output;
  EXPECT_NE(r.output.find(file + c.where), std::string::npos)
      << "'" << file << c.where << "' not in: " << r.output;
  EXPECT_NE(r.output.find(std::string("key '") + c.key), std::string::npos)
      << "key '" << c.key << "' not named: " << r.output;
  EXPECT_NE(r.output.find(c.also), std::string::npos) << "'" << c.also << "' not in: " << r.output;
  for (char ch : r.output) {
    const unsigned char u = static_cast<unsigned char>(ch);
    if ((u < 0x20 && ch != '\n') || u == 0x7f) {
      ADD_FAILURE() << "raw control byte " << int(u) << " in: " << r.output;
      break;
    }
  }
  EXPECT_EQ(r.output.find("\xc2\x9b"), std::string::npos) << "raw C1 control in the message";
  EXPECT_FALSE(fs::exists(tmp.Path("out"))) << "output folder written: " << r.output;
}

INSTANTIATE_TEST_SUITE_P(Cases, BadInput, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

TEST(BadInputSuite, HasAtLeastSixtyCases) { EXPECT_GE(Cases().size(), 60u); }

}  // namespace
}  // namespace quadsim

namespace quadsim {
namespace {

// ---- documented-valid inputs that must run (issue 9, "Found")

// Issue 21 item 8: `figures: false` in a scenario, as in a study file (it was refused: "expected
// a map of keys"); the map form still works.
TEST(ValidInput, FiguresFalseInAScenario) {
  EXPECT_FALSE(ParseScenario("figures: false\n", "s.yaml", ".").figures);
  EXPECT_TRUE(ParseScenario("figures: true\n", "s.yaml", ".").figures);
  EXPECT_FALSE(ParseScenario("figures: {enabled: false}\n", "s.yaml", ".").figures);
}

// Issue 21 item 8: paths typed on the command line are relative to the working folder (the
// airframe guide's `quadsim run apps/scenarios/setpoint.yaml --set model=my_quad.xml` looked for
// apps/scenarios/my_quad.xml); paths in the file stay relative to the file.
TEST(ValidInput, SetPathsResolveAgainstTheWorkingFolder) {
  TempDir tmp;
  tmp.Write("sub/s.yaml", std::string(kScenario) + "gains: g.yaml\n");
  tmp.Write("sub/g.yaml", "controller: bsmc\n");
  tmp.Write("g.yaml", "controller: bsmc\nc_x: 2\n");
  const Result r = Quadsim("run sub/s.yaml --quiet --no-video --out out --set model=" +
                               Q(kSource + "/models/quadrotor.xml") + " --set gains=g.yaml",
                           tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(tmp.Path("out/metrics.json"));
  std::stringstream m;
  m << in.rdbuf();
  EXPECT_NE(m.str().find("\"gains_file\": \"g.yaml\""), std::string::npos) << m.str();
  // relative model path typed from the source folder: models/quadrotor.xml of the working folder
  const Result rel = Quadsim("run " + Q(tmp.Path("sub/s.yaml")) + " --quiet --no-video --out " +
                                 Q(tmp.Path("out2")) + " --set model=models/quadrotor.xml",
                             kSource);
  EXPECT_EQ(rel.exit_code, 0) << rel.output;
}

// The shipped studies name files relative to the study file; the paths are resolved once (they
// were resolved again against the base scenario's folder: "apps/scenarios/apps/studies/...").
TEST(ValidInput, ShippedStudiesParseAsTheReadmeCallsThem) {
  const fs::path cwd = fs::current_path();
  fs::current_path(kSource);
  for (const char* f : {"apps/studies/envelope_tuned.yaml", "apps/studies/grid.yaml",
                        "apps/studies/envelope.yaml", "apps/studies/mass.yaml"}) {
    try {
      const SweepSpec spec = LoadSweepSpec(f, {});
      EXPECT_FALSE(spec.axes.empty()) << f;
    } catch (const std::exception& e) {
      ADD_FAILURE() << f << ": " << e.what();
    }
  }
  fs::current_path(cwd);
}

// compare with a gains file relative to the working folder, and a run shorter than the default
// zoom window (10-10.1 s): both ran into "file not found" / "gnuplot failed" before.
TEST(ValidInput, CompareWithRelativeGainsAndShortDuration) {
  TempDir tmp;
  const Result r = Quadsim("compare --plant analytic --no-hold --duration 5 --heavy-mass 0 "
                           "--gains-smc apps/gains/smc.yaml --threads 2 --quiet --out " +
                               Q(tmp.Path("out")),
                           kSource);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(tmp.Path("out/compare.csv")));
  EXPECT_TRUE(fs::exists(tmp.Path("out/compare_controls_zoom.png")));
}

}  // namespace
}  // namespace quadsim

namespace quadsim {
namespace {

// `--threads 100000` is documented-valid: it aborted (thread creation failed and the started
// threads were never joined). Threads are clamped to kMaxThreads and to the number of jobs.
TEST(ValidInput, HugeThreadCountIsClampedAndEveryJobRuns) {
  EXPECT_EQ(ThreadsFor(1000000, 100000), kMaxThreads);
  EXPECT_EQ(ThreadsFor(3, 100000), 3);
  EXPECT_EQ(ThreadsFor(0, 5), 1);
  std::vector<int> done(5000, 0);
  ParallelFor(5000, 100000, [&](int i) { done[i] = i + 1; });
  for (int i = 0; i < 5000; ++i) ASSERT_EQ(done[i], i + 1) << i;

  TempDir tmp;
  tmp.Write("scn.yaml", kScenario);
  tmp.Write("s.yaml", Sweep("grid: {mass: [1, 1.5, 2]}\n"));
  const Result r = Quadsim("sweep s.yaml --threads 100000 --quiet --out out", tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(tmp.Path("out/runs.csv")));
}

}  // namespace
}  // namespace quadsim

namespace quadsim {
namespace {

std::vector<std::string> Names(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  std::sort(out.begin(), out.end());
  return out;
}

// An existing --out folder kept an earlier run's files beside the new ones: the second run
// (no figures) must leave only its own outputs, and the user's own file untouched.
TEST(ValidInput, RerunIntoAnExistingOutFolderLeavesOnlyTheNewOutputs) {
  TempDir tmp;
  tmp.Write("scn.yaml", "duration: 0.3\nvideo: {enabled: false}\n");
  tmp.Write("out/notes.txt", "mine\n");
  Result r = Quadsim("run scn.yaml --no-video --quiet --out out", tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(tmp.Path("out/position.png")) || Names(tmp.Path("out")).size() > 4)
      << "the first run writes figures";
  r = Quadsim("run scn.yaml --no-video --quiet --out out --set figures.enabled=false", tmp.path());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(Names(tmp.Path("out")),
            (std::vector<std::string>{".quadsim-outputs", "metrics.json", "notes.txt",
                                      "timeseries.csv"}));
}

}  // namespace
}  // namespace quadsim
