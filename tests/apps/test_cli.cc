// `quadsim run` as a user and a script see it (docs/contracts.md): the built binary is run as a child
// process. Bad input exits 2 naming file, line and key, and leaves no output; short flights
// write timeseries.csv / metrics.json with the contract's columns and fields and the figures at
// their documented pixel sizes; a diverging flight is a result (exit 0), not a crash; the same
// scenario twice gives the same metrics.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <fcntl.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "apps/io/scenario.h"
#include "tests/apps/test_util.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

using testing_util::kBinary;
using testing_util::Q;
using testing_util::Quadsim;
using testing_util::Result;

// A temp folder per test (tests/apps/test_util.h), named after this binary.
class TempDir : public testing_util::TempDir {
 public:
  TempDir() : testing_util::TempDir("quadsim_test_cli") {}
};

nlohmann::json ReadJson(const std::string& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

// Width and height from a PNG's IHDR chunk (bytes 16..23, big-endian), {0, 0} if not a PNG.
std::pair<int, int> PngSize(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  unsigned char h[24] = {0};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(sig, sig + 8, h)) return {0, 0};
  auto be = [&](int o) { return (h[o] << 24) | (h[o + 1] << 16) | (h[o + 2] << 8) | h[o + 3]; };
  return {be(16), be(20)};
}

// Files in a folder (names), or empty if absent.
std::vector<std::string> Listing(const std::string& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::exists(dir, ec)) return out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  return out;
}

// A 1.5 s flight of the shipped set point scenario (no video): fast, and past the first
// transients. Each test gets its own output folder.
const std::string kSetpoint = ScenarioDir() + "/setpoint.yaml";

TEST(Cli, ShortRunWritesTheSpecContract) {
  TempDir tmp;
  const std::string out = tmp.Path("out");
  const Result r = Quadsim("run " + Q(kSetpoint) + " --no-video --out " + Q(out) +
                           " --set duration=1.5 --set mass=2");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Not a terminal: no live progress or summary table, and no libx264/libav chatter, but the
  // run's warnings (the set point's sign() at stage timing, docs/control.md; ideal actuation
  // flew infeasible commands: the 2 kg take-off asks for more than the rotors give), the note
  // of the overridden mass and the final one-line status (apps/cli/console.h); before, nothing.
  std::vector<std::string> said;
  std::stringstream ls(r.output);
  for (std::string l; std::getline(ls, l);) said.push_back(l);
  ASSERT_EQ(said.size(), 4u) << r.output;
  EXPECT_EQ(said[0].rfind("quadsim: setpoint: warning: control_rate: stage with sign()", 0), 0u)
      << said[0];
  EXPECT_EQ(said[1].rfind("quadsim: setpoint: the scenario overrides the model's mass", 0), 0u)
      << said[1];
  EXPECT_EQ(said[2].rfind("quadsim: setpoint: warning: infeasible rotor commands: ", 0), 0u)
      << said[2];
  EXPECT_NE(said[2].find("not a physical flight"), std::string::npos) << said[2];
  EXPECT_EQ(said[3].rfind("quadsim: setpoint: ok, IAE total ", 0), 0u) << said[3];
  EXPECT_NE(said[3].find("1.50 s simulated"), std::string::npos) << said[3];
  EXPECT_NE(said[3].find("; outputs in " + out), std::string::npos) << said[3];

  // timeseries.csv: the docs/contracts.md columns, 1 kHz rows by default (dt 1e-3): 1501 rows.
  std::ifstream csv(out + "/timeseries.csv");
  ASSERT_TRUE(csv.good());
  std::string header;
  std::getline(csv, header);
  std::vector<std::string> cols;
  std::stringstream hs(header);
  for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  for (const char* c : {"t", "x", "y", "z", "phi", "theta", "psi", "x_des", "y_des", "z_des",
                        "phi_des", "theta_des", "psi_des", "T", "tau_phi", "tau_theta",
                        "tau_psi", "w1", "w2", "w3", "w4"}) {
    EXPECT_NE(std::find(cols.begin(), cols.end(), c), cols.end()) << "column " << c;
  }
  int rows = 0;
  std::string line, last;
  while (std::getline(csv, line)) {
    ++rows;
    last = line;
  }
  EXPECT_EQ(rows, 1501);
  EXPECT_EQ(last.substr(0, last.find(',')), "1.5");

  // metrics.json: docs/contracts.md fields; the overrides took effect.
  const nlohmann::json m = ReadJson(out + "/metrics.json");
  EXPECT_EQ(m["status"], "ok");
  for (const char* ch : {"x", "y", "z", "phi", "theta", "psi"}) {
    ASSERT_TRUE(m["iae"].contains(ch)) << ch;
    EXPECT_TRUE(m["iae"][ch].is_number()) << ch;
  }
  for (const char* k : {"rise_time", "settling_time", "overshoot"}) {
    EXPECT_TRUE(m.contains(k) && m[k].is_object()) << k;
  }
  EXPECT_DOUBLE_EQ(m["t_end"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(m["mass"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(m["scenario"]["duration"].get<double>(), 1.5);

  // Figures (documented sizes: 1200x900 time plots, 1000x900 3D path); no wind figure without
  // wind; no video with --no-video; no temporary files left.
  for (const char* f : {"position.png", "attitude.png", "controls.png", "rotors.png"}) {
    EXPECT_EQ(PngSize(out + "/" + f), std::make_pair(1200, 900)) << f;
  }
  EXPECT_EQ(PngSize(out + "/path3d.png"), std::make_pair(1000, 900));
  EXPECT_FALSE(fs::exists(out + "/wind.png"));
  EXPECT_FALSE(fs::exists(out + "/video.mp4"));
  for (const auto& f : Listing(out)) EXPECT_EQ(f.find(".tmp"), std::string::npos) << f;
}

TEST(Cli, WindRunHasAWindFigureAndLogRateDecimatesRows) {
  TempDir tmp;
  const std::string out = tmp.Path("out");
  const Result r = Quadsim("run " + Q(ScenarioDir() + "/wind.yaml") + " --no-video --out " +
                           Q(out) + " --set duration=1 --set log.rate=100");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(PngSize(out + "/wind.png"), std::make_pair(1200, 900));
  std::ifstream csv(out + "/timeseries.csv");
  int lines = 0;
  for (std::string l; std::getline(csv, l);) ++lines;
  EXPECT_EQ(lines, 1 + 101);  // header + t = 0, 0.01, ..., 1.00
}

struct BadRun {
  const char* name;
  const char* yaml;   // scenario text ("" = use the shipped set point)
  const char* extra;  // extra arguments
  const char* where;  // ":LINE:" or ": --set ..."
  const char* key;
};

class CliBadInput : public ::testing::TestWithParam<BadRun> {};

// Every documented bad input: exit 2, a message naming the file, where and the key, and no
// output folder.
TEST_P(CliBadInput, ExitsTwoNamingFileLineAndKeyAndWritesNothing) {
  const BadRun& c = GetParam();
  TempDir tmp;
  const std::string file = std::string(c.yaml).empty() ? kSetpoint : tmp.Write("bad.yaml", c.yaml);
  const std::string out = tmp.Path("out");
  const Result r =
      Quadsim("run " + Q(file) + " --no-video --out " + Q(out) + " " + std::string(c.extra));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(file), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(c.where), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(std::string("key '") + c.key + "'"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "output folder left behind";
}

INSTANTIATE_TEST_SUITE_P(
    Cases, CliBadInput,
    ::testing::Values(
        BadRun{"unknown_key", "duration: 1\nspeed: 3\n", "", ":2:", "speed"},
        BadRun{"wrong_type", "duration: 1\nvideo: {fps: fast}\n", "", ":2:", "video.fps"},
        BadRun{"out_of_range", "dt: 1\n", "", ":1:", "dt"},
        BadRun{"missing_model", "model: missing.xml\n", "", ":1:", "model"},
        BadRun{"missing_gains", "duration: 1\n\ngains: missing_gains.yaml\n", "", ":3:", "gains"},
        BadRun{"bad_set", "", "--set mass=heavy", ": --set mass=heavy", "mass"},
        BadRun{"bad_set_key", "", "--set nosuchkey=1", ": --set nosuchkey=1", "nosuchkey"}),
    [](const ::testing::TestParamInfo<BadRun>& i) { return std::string(i.param.name); });

TEST(Cli, UnwritableOutputFolderExitsTwoAndWritesNothing) {
  TempDir tmp;
  // A regular file where a folder is needed: creating out/ under it fails even as root (a
  // chmod'ed folder would not stop root).
  const std::string blocker = tmp.Write("blocker", "not a folder\n");
  for (const std::string& out : {blocker + "/out", blocker}) {
    const Result r = Quadsim("run " + Q(kSetpoint) + " --no-video --out " + Q(out) +
                             " --set duration=0.5");
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find(kSetpoint), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("key '--out'"), std::string::npos) << r.output;
  }
  EXPECT_EQ(Listing(tmp.Path("")), std::vector<std::string>{"blocker"});
}

TEST(Cli, MissingScenarioFileExitsTwo) {
  TempDir tmp;
  const Result r = Quadsim("run " + Q(tmp.Path("none.yaml")) + " --no-video --out " +
                           Q(tmp.Path("out")));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(tmp.Path("none.yaml")), std::string::npos) << r.output;
  // why (errno) and where it looked (issue 21 item 6)
  EXPECT_NE(r.output.find("No such file or directory (looked for " + tmp.Path("none.yaml") + ")"),
            std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(tmp.Path("out")));
}

// `quadsim fly s.yaml` named no word of what was wrong (issue 21 item 6).
TEST(Cli, UnknownSubcommandIsNamed) {
  const Result r = Quadsim("fly s.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown subcommand 'fly'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("run, sweep, compare, tune"), std::string::npos) << r.output;
}

// An airframe far beyond its thrust limit (Ω_max gives 19.2 kg, docs/reproduction.md) cannot fly: the run
// finishes (exit 0) and reports the flight status with its time, it does not crash the program.
TEST(Cli, DivergingFlightIsAResultNotACrash) {
  TempDir tmp;
  const std::string out = tmp.Path("out");
  const Result r = Quadsim("run " + Q(ScenarioDir() + "/circle.yaml") + " --no-video --out " +
                           Q(out) + " --set duration=4 --set mass=200");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json m = ReadJson(out + "/metrics.json");
  const std::string status = m["status"];
  EXPECT_TRUE(status == "diverged" || status == "crashed") << status;
  ASSERT_TRUE(m["status_time"].is_number());
  EXPECT_GE(m["status_time"].get<double>(), 0.0);
  EXPECT_LE(m["status_time"].get<double>(), 4.0);
}

// Same scenario, two processes: identical metrics (wall-clock fields aside), bit for bit.
TEST(Cli, SameScenarioTwiceGivesIdenticalMetrics) {
  TempDir tmp;
  nlohmann::json m[2];
  for (int i = 0; i < 2; ++i) {
    const std::string out = tmp.Path("out" + std::to_string(i));
    const Result r = Quadsim("run " + Q(ScenarioDir() + "/wind.yaml") + " --no-video --out " +
                             Q(out) + " --set duration=1.5 --set figures.enabled=false");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    m[i] = ReadJson(out + "/metrics.json");
    m[i].erase("wall_time");
    m[i].erase("real_time_factor");
    m[i].erase("setup_time");
  }
  EXPECT_EQ(m[0].dump(), m[1].dump());
  std::ifstream a(tmp.Path("out0/timeseries.csv")), b(tmp.Path("out1/timeseries.csv"));
  std::stringstream sa, sb;
  sa << a.rdbuf();
  sb << b.rdbuf();
  EXPECT_EQ(sa.str(), sb.str());
}

// ---- a CLI that talks in scripts (issue 21 item 7): stderr is a pipe in every test here

TEST(Cli, InAScriptProgressComesAsLinesAndQuietKeepsOnlyTheStatus) {
  TempDir tmp;
  const std::string run = "run " + Q(kSetpoint) + " --no-video --set duration=1 --set "
                          "figures.enabled=false --out " + Q(tmp.Path("out"));
  // every 0 s instead of every 5 s, so that a short flight shows its progress lines
  const std::string env = "QUADSIM_PROGRESS_EVERY=0 timeout -s KILL 60 " + Q(kBinary) + " ";
  Result r = testing_util::Shell(env + run + " 2>&1 </dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("quadsim: setpoint: sim "), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\r'), std::string::npos) << "a terminal's live line in a pipe";
  EXPECT_NE(r.output.find("quadsim: setpoint: ok, IAE total "), std::string::npos) << r.output;
  r = testing_util::Shell(env + run + " -q 2>&1 </dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.find(" sim "), std::string::npos) << r.output;
  // warnings (here: ideal actuation flew infeasible commands) and the status line stay
  EXPECT_NE(r.output.find("quadsim: setpoint: warning: infeasible rotor commands"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("\nquadsim: setpoint: ok, IAE total "), std::string::npos) << r.output;
}

TEST(Cli, VersionNamesQuadsimAndMujoco) {
  const Result r = Quadsim("--version");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output.rfind("quadsim 0.", 0), 0u) << r.output;
  EXPECT_NE(r.output.find("(MuJoCo 2.2.2)"), std::string::npos) << r.output;
}

// ---- the --out folder (issue 21 items 4 and 5; apps/cli/out_dir.h)

std::string ReadFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A file of the user's where an output would go is never replaced: exit 2 naming it, nothing
// written (before: exit 0 and the file replaced). A run's own outputs are replaced by the next.
TEST(Cli, AUsersFileInTheOutputFolderIsNeverReplaced) {
  TempDir tmp;
  const std::string out = tmp.Path("o");
  fs::create_directories(out);
  std::ofstream(out + "/timeseries.csv") << "mine\n";
  const std::string run = "run " + Q(kSetpoint) + " --no-video -q --set duration=0.2 --set "
                          "figures.enabled=false --out " + Q(out);
  Result r = Quadsim(run);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(out + "/timeseries.csv: exists and was not written by an earlier "
                                "quadsim run"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("key '--out'"), std::string::npos) << r.output;
  EXPECT_EQ(ReadFile(out + "/timeseries.csv"), "mine\n");
  EXPECT_FALSE(fs::exists(out + "/metrics.json"));
  for (const auto& f : Listing(out)) EXPECT_EQ(f, "timeseries.csv");
  // moved away: the run writes, and a second run replaces its own files
  fs::rename(out + "/timeseries.csv", tmp.Path("mine.csv"));
  ASSERT_EQ(Quadsim(run).exit_code, 0);
  r = Quadsim(run);
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(fs::exists(out + "/metrics.json"));
  // timeseries.csv and metrics.json are refused before the flight (the run writes them in any
  // case); a user's file under another output's name (a figure) when the run is committed
  const std::string other = tmp.Path("o2");
  fs::create_directories(other);
  std::ofstream(other + "/position.png") << "mine\n";
  r = Quadsim("run " + Q(kSetpoint) + " --no-video -q --set duration=0.2 --out " + Q(other));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(other + "/position.png: exists and was not written"), std::string::npos)
      << r.output;
  EXPECT_EQ(ReadFile(other + "/position.png"), "mine\n");
  for (const auto& f : Listing(other)) EXPECT_EQ(f, "position.png");
}

// The staging folder of a run whose process no longer exists (killed with SIGKILL) is removed
// by the next run into the folder; a live process's is kept.
TEST(Cli, TheNextRunRemovesTheStagingOfADeadRun) {
  TempDir tmp;
  const std::string out = tmp.Path("o");
  const pid_t dead = fork();
  if (dead == 0) _exit(0);
  ASSERT_GT(dead, 0);
  waitpid(dead, nullptr, 0);
  const std::string stale = out + "/.quadsim-partial." + std::to_string(dead) + ".0";
  const std::string live = out + "/.quadsim-partial." + std::to_string(getpid()) + ".0";
  fs::create_directories(stale + "/sub");
  std::ofstream(stale + "/sub/timeseries.csv.tmp") << "1,2\n";
  fs::create_directories(live);
  const Result r = Quadsim("run " + Q(kSetpoint) + " --no-video -q --set duration=0.2 --set "
                           "figures.enabled=false --out " + Q(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(live));
}

// A small file system of its own (a 64 KiB tmpfs, mounted for the test and unmounted after):
// a disk that really fills up. Mounting needs root (CAP_SYS_ADMIN), which CI's machine has.
class SmallDisk {
 public:
  explicit SmallDisk(const std::string& dir) : dir_(dir) {
    fs::create_directories(dir_);
    mounted_ = std::system(("mount -t tmpfs -o size=64k quadsim-test-small-disk " + Q(dir_) +
                           " 2>/dev/null").c_str()) == 0;
  }
  ~SmallDisk() {
    if (mounted_) std::system(("umount " + Q(dir_)).c_str());
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  bool mounted() const { return mounted_; }
  // Fills the disk to its last byte with one file (`name`): the next write gets ENOSPC.
  void Fill(const std::string& name) const {
    std::FILE* f = std::fopen((fs::path(dir_) / name).c_str(), "wb");
    ASSERT_NE(f, nullptr);
    std::setvbuf(f, nullptr, _IONBF, 0);
    const std::string block(4096, 'x');
    while (std::fwrite(block.data(), 1, block.size(), f) == block.size()) {
    }
    std::fclose(f);
  }

 private:
  std::string dir_;
  bool mounted_ = false;
};

// Issue 21 item 6: a full disk was "internal error: .../.quadsim-partial.123.0/timeseries.csv:
// write failed (disk full?)", naming the staging path. GIVEN a 64 KiB disk WHEN a run's
// timeseries.csv, a run's video, or (on a disk already full) a sweep's outputs cannot be
// written THEN exit 1 with one line naming the final file and "the disk is full (No space left
// on device)", and nothing is left on the disk.
TEST(Cli, AFullDiskIsReportedAsSuchNamingTheFileAndNothingIsLeft) {
  TempDir tmp;
  const std::string disk = tmp.Path("disk");
  SmallDisk small(disk);
  if (!small.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here (needs root)";
  const std::string full = "the disk is full (No space left on device); partial outputs removed";
  {
    const std::string out = disk + "/o";
    const Result r = Quadsim("run " + Q(kSetpoint) + " --no-video --out " + Q(out));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("quadsim: " + out + "/timeseries.csv: cannot write: " + full),
              std::string::npos) << r.output;
    EXPECT_EQ(r.output.find(".quadsim-partial"), std::string::npos) << r.output;
    EXPECT_EQ(r.output.find("internal error"), std::string::npos) << r.output;
    EXPECT_TRUE(Listing(disk).empty()) << r.output;
  }
  {
    const std::string out = disk + "/v";
    const Result r = Quadsim("run " + Q(kSetpoint) + " --set duration=1 --out " + Q(out));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    // the video or the last frame, whichever fills the disk (by the encoder's bytes)
    EXPECT_TRUE(r.output.find(out + "/video.mp4") != std::string::npos ||
                r.output.find(out + "/last_frame.png") != std::string::npos) << r.output;
    EXPECT_NE(r.output.find(full), std::string::npos) << r.output;
    EXPECT_TRUE(Listing(disk).empty()) << r.output;
  }
  {
    const std::string scn = tmp.Write("s/scn.yaml", "duration: 0.2\nvideo: {enabled: false}\n");
    const std::string study = tmp.Write("s/study.yaml", "base: scn.yaml\nplant: analytic\n"
                                                        "grid: {mass: [1, 1.2]}\nfigures: false\n");
    small.Fill("filler");
    const std::string out = disk + "/s";
    const Result r = Quadsim("sweep " + Q(study) + " --out " + Q(out));
    EXPECT_EQ(r.exit_code, 1) << r.output;
    EXPECT_NE(r.output.find("quadsim: " + out + "/runs.csv: cannot write: " + full),
              std::string::npos) << r.output;
    EXPECT_EQ(Listing(disk), std::vector<std::string>{"filler"}) << r.output;
  }
}

// SIGINT and SIGTERM end a run through the failure path: staging removed (and the output
// folder, which the run created), one line naming the signal, exit status 130 and 143.
TEST(Cli, SigintAndSigtermRemoveThePartialOutputsAndExit130And143) {
  for (int sig : {SIGINT, SIGTERM}) {
    TempDir tmp;
    const std::string out = tmp.Path("o"), log = tmp.Path("stderr.txt");
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, STDERR_FILENO);
      signal(SIGINT, SIG_DFL);
      execl(kBinary.c_str(), kBinary.c_str(), "run", kSetpoint.c_str(), "--no-video", "-q",
            "--set", "duration=600", "--out", out.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    // wait until the run writes into its staging folder, then interrupt it
    bool staged = false;
    for (int i = 0; i < 600 && !staged; ++i) {
      for (const auto& f : Listing(out)) {
        if (f.rfind(".quadsim-partial.", 0) == 0 && !Listing(out + "/" + f).empty()) {
          staged = true;
        }
      }
      if (!staged) std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    EXPECT_TRUE(staged);
    kill(pid, sig);
    int status = 0;
    waitpid(pid, &status, 0);
    ASSERT_TRUE(WIFEXITED(status)) << "ended by signal " << WTERMSIG(status);
    EXPECT_EQ(WEXITSTATUS(status), 128 + sig);
    EXPECT_NE(ReadFile(log).find(std::string("quadsim: interrupted (") +
                                 (sig == SIGINT ? "SIGINT" : "SIGTERM") +
                                 "): stopped, partial outputs removed\n"),
              std::string::npos)
        << ReadFile(log);
    EXPECT_FALSE(fs::exists(out)) << "partial outputs left";
  }
}

}  // namespace
}  // namespace quadsim
