// Lean runs (issue 10): the time series streamed to timeseries.csv as the flight runs is the file
// the in-memory series gave; a stream that is not committed (a failed or interrupted run) leaves
// no file; the figures' trace stays bounded and keeps exact extremes and the last row; a run
// without video never maps the renderer (OSMesa) or the encoder (libav*), a run with video does,
// and a missing video module is a clear error that writes nothing.
#include <fcntl.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "apps/io/outputs.h"
#include "apps/io/write_error.h"
#include "apps/io/scenario.h"
#include "apps/run/runner.h"
#include "controller/sim/columns.h"
#include "test_util.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;
using testing_util::kBinary;
using testing_util::Q;
using testing_util::Quadsim;
using testing_util::Result;
using testing_util::Shell;
using testing_util::TempDir;

std::string SourcePath(const std::string& rel) {
  return std::string(QUADSIM_SOURCE_DIR) + "/" + rel;
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Every entry of a folder (hidden temporary files included).
std::vector<std::string> Entries(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  return out;
}

// Collects the rows a run hands to RunOptions::rows.
class KeepRows : public RowSink {
 public:
  void Row(const double* v, std::size_t n) override {
    data.insert(data.end(), v, v + n);
    ++rows;
  }
  std::vector<double> data;
  std::size_t rows = 0;
};

// The rows streamed to the sink are the rows kept in memory, value for value, and CsvStream
// writes for them the bytes WriteTimeSeriesCsv writes for the whole series (a wind scenario: the
// disturbance columns are not zero; log.rate 250 Hz: every 4th step plus the last one).
TEST(Streaming, StreamedRowsAndCsvEqualTheInMemorySeries) {
  TempDir tmp;
  const Scenario s = LoadScenario(SourcePath("apps/scenarios/wind.yaml"),
                                  {"video.enabled=false", "duration=1.003", "log.rate=250"});
  CsvStream csv(tmp.Path("streamed.csv"), TimeSeriesColumnNames());
  KeepRows keep;
  class Both : public RowSink {
   public:
    Both(RowSink* a, RowSink* b) : a_(a), b_(b) {}
    void Row(const double* v, std::size_t n) override {
      a_->Row(v, n);
      b_->Row(v, n);
    }

   private:
    RowSink *a_, *b_;
  } both(&csv, &keep);
  RunOptions o;
  o.keep_timeseries = true;
  o.rows = &both;
  const RunResult r = RunScenario(s, o);
  ASSERT_EQ(r.status, FlightStatus::kOk) << r.error;
  // 1.003 s at 1 ms: steps 0, 4, ..., 1000 (251 rows) and the last, 1003.
  EXPECT_EQ(r.timeseries.rows(), 252u);
  EXPECT_EQ(keep.rows, r.timeseries.rows());
  ASSERT_EQ(keep.data.size(), r.timeseries.data.size());
  for (std::size_t i = 0; i < keep.data.size(); ++i) {
    ASSERT_EQ(keep.data[i], r.timeseries.data[i]) << "value " << i;  // bit for bit
  }
  EXPECT_FALSE(fs::exists(tmp.Path("streamed.csv"))) << "the final name exists before Commit";
  csv.Commit();
  WriteTimeSeriesCsv(tmp.Path("memory.csv"), r.timeseries);
  const std::string streamed = Slurp(tmp.Path("streamed.csv"));
  EXPECT_EQ(streamed, Slurp(tmp.Path("memory.csv")));
  EXPECT_EQ(std::count(streamed.begin(), streamed.end(), '\n'), 253);  // header + rows
  // Without keep_timeseries the run holds no rows but streams the same ones.
  KeepRows only;
  RunOptions lean;
  lean.keep_timeseries = false;
  lean.rows = &only;
  const RunResult r2 = RunScenario(s, lean);
  EXPECT_EQ(r2.timeseries.data.size(), 0u);
  EXPECT_EQ(only.data, keep.data);
}

// The background writer (quadsim run's) writes the bytes the synchronous one writes: rows
// spanning several blocks (and a partial last one), rows of varying width, values that need
// every digit; and destroyed uncommitted with blocks still queued, it leaves nothing.
TEST(Streaming, BackgroundWriterWritesTheSameBytes) {
  TempDir tmp;
  const std::size_t n_rows = 5 * CsvStream::kBlockRows + 17;
  {
    CsvStream sync(tmp.Path("sync.csv"), {"t", "a", "b"});
    CsvStream bg(tmp.Path("bg.csv"), {"t", "a", "b"}, /*background=*/true);
    for (std::size_t k = 0; k < n_rows; ++k) {
      const double row[3] = {k * 1e-3, std::sin(0.1 * k) / 3.0, 1.0 / (k + 1.0)};
      const std::size_t w = k % 7 == 0 ? 2 : 3;
      sync.Row(row, w);
      bg.Row(row, w);
    }
    sync.Commit();
    bg.Commit();
    EXPECT_EQ(bg.rows(), static_cast<long long>(n_rows));
  }
  const std::string a = Slurp(tmp.Path("sync.csv"));
  EXPECT_EQ(std::count(a.begin(), a.end(), '\n'), static_cast<long>(n_rows + 1));
  EXPECT_EQ(Slurp(tmp.Path("bg.csv")), a);
  {
    CsvStream bg(tmp.Path("gone.csv"), {"t"}, /*background=*/true);
    const double v = 1.5;
    for (std::size_t k = 0; k < 4 * CsvStream::kBlockRows; ++k) bg.Row(&v, 1);
  }
  EXPECT_FALSE(fs::exists(tmp.Path("gone.csv")));
  EXPECT_EQ(Entries(tmp.path()).size(), 2u);  // sync.csv, bg.csv: no temporary file left
}

// A stream destroyed without Commit (the run failed, was cancelled, or threw) removes its
// temporary file: no file at all is left, and an earlier file of that name stays whole.
TEST(Streaming, UncommittedStreamLeavesNoFileAndKeepsTheOldOne) {
  TempDir tmp;
  const std::vector<double> row = {0.5, -1.25, 3e-9};
  {
    CsvStream csv(tmp.Path("a.csv"), {"t", "x", "y"});
    for (int k = 0; k < 100000; ++k) csv.Row(row.data(), row.size());  // > 1 MiB: written out
    EXPECT_EQ(Entries(tmp.path()).size(), 1u) << "the temporary file";
  }
  EXPECT_TRUE(Entries(tmp.path()).empty());
  tmp.Write("b.csv", "t\n1\n");
  {
    CsvStream csv(tmp.Path("b.csv"), {"t", "x", "y"});
    for (int k = 0; k < 100000; ++k) csv.Row(row.data(), row.size());
    EXPECT_EQ(Slurp(tmp.Path("b.csv")), "t\n1\n");
  }
  EXPECT_EQ(Slurp(tmp.Path("b.csv")), "t\n1\n");
  EXPECT_EQ(Entries(tmp.path()), std::vector<std::string>{"b.csv"});
  {
    CsvStream csv(tmp.Path("b.csv"), {"t", "x", "y"});
    csv.Row(row.data(), row.size());
    csv.Commit();
  }
  EXPECT_EQ(Slurp(tmp.Path("b.csv")), "t,x,y\n0.5,-1.25,3e-09\n");
}

// A cancelled quadsim run (SIGINT / SIGTERM kill it; here the flight is ended by a file-size
// limit while the CSV streams) leaves no timeseries.csv under the final name: see
// test_guard_outputs (GuardAtomic). Here: a failed run (a video whose module is missing) writes
// nothing at all, and says what is missing (exit 1, docs/contracts.md).
// Issue 21 item 6: a write on a full disk is said as such. /dev/full fails every write with
// ENOSPC, as a full disk does (no root needed; test_cli fills a real tmpfs).
TEST(Streaming, AWriteOnAFullDeviceReportsTheDiskIsFull) {
  const int fd = ::open("/dev/full", O_WRONLY | O_CLOEXEC);
  ASSERT_GE(fd, 0);
  const std::string bytes(100, 'x');
  EXPECT_EQ(WriteAllBytes(fd, bytes.data(), bytes.size()), ENOSPC);
  EXPECT_EQ(WriteAllBytes(fd, bytes.data(), 0), 0);  // nothing to write: no write at all
  ::close(fd);
  EXPECT_EQ(WriteFailureText(ENOSPC), "the disk is full (No space left on device)");
  EXPECT_EQ(WriteFailureText(EDQUOT), "the disk quota is exceeded (Disk quota exceeded)");
  EXPECT_EQ(WriteFailureText(EACCES), "Permission denied");
}

TEST(Streaming, MissingVideoModuleIsAClearErrorAndWritesNothing) {
  TempDir tmp;
  const std::string out = tmp.Path("out");
  const Result r = Quadsim(" run " + Q(SourcePath("apps/scenarios/setpoint.yaml")) + " --out " +
                           Q(out) + " --quiet --set duration=0.2 --set figures.enabled=false");
  ASSERT_EQ(r.exit_code, 0) << r.output;  // the module of this build is found
  EXPECT_TRUE(fs::exists(out + "/video.mp4"));
  const std::string missing = tmp.Path("nowhere/libquadsim_video.so");
  const std::string cmd = "QUADSIM_VIDEO_MODULE=" + Q(missing) + " " + Q(kBinary) + " run " +
                          Q(SourcePath("apps/scenarios/setpoint.yaml")) + " --out " +
                          Q(tmp.Path("out3")) + " --quiet --set duration=0.2 2>&1 </dev/null";
  const Result failed = Shell(cmd);
  const std::string& text = failed.output;
  EXPECT_EQ(failed.exit_code, 1) << text;
  EXPECT_NE(text.find("libquadsim_video.so"), std::string::npos) << text;
  EXPECT_NE(text.find(missing), std::string::npos) << "names where it looked: " << text;
  EXPECT_NE(text.find("--no-video"), std::string::npos) << text;
  EXPECT_FALSE(fs::exists(tmp.Path("out3"))) << "a failed run left its folder";
}

// The libraries mapped into this process (/proc/self/maps) whose name contains `part`.
bool Mapped(const std::string& part) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (line.find(part) != std::string::npos) return true;
  }
  return false;
}

// quadsim_app (what the binary and this test link) does not need OSMesa or libav: a run without
// video maps neither; the first run with video loads the module, and with it both (which shows
// that the check sees them when they are there). One test: both halves in one process, in order.
TEST(Streaming, HeadlessRunMapsNoRendererOrEncoderAndVideoLoadsThem) {
  TempDir tmp;
  Scenario s = LoadScenario(SourcePath("apps/scenarios/setpoint.yaml"), {"duration=0.1"});
  RunOptions headless;
  headless.keep_timeseries = false;
  const RunResult a = RunScenario(s, headless);  // no video_path: headless
  ASSERT_EQ(a.status, FlightStatus::kOk) << a.error;
  EXPECT_FALSE(Mapped("libOSMesa"));
  EXPECT_FALSE(Mapped("libavcodec"));
  EXPECT_FALSE(Mapped("libLLVM"));
  EXPECT_FALSE(Mapped("libquadsim_video"));
  RunOptions video;
  video.keep_timeseries = false;
  video.video_path = tmp.Path("v.mp4");
  const RunResult b = RunScenario(s, video);
  ASSERT_EQ(b.status, FlightStatus::kOk) << b.error;
  EXPECT_GT(b.frames, 0);
  EXPECT_TRUE(fs::exists(tmp.Path("v.mp4")));
  EXPECT_TRUE(Mapped("libquadsim_video"));
  EXPECT_TRUE(Mapped("libOSMesa"));
  EXPECT_TRUE(Mapped("libavcodec"));
}

// The quadsim binary itself needs neither (its ELF NEEDED entries): `quadsim --help` and the
// studies start without them.
TEST(Streaming, BinaryDoesNotNeedRendererOrEncoder) {
  const std::string cmd = "readelf -d " + Q(kBinary) + " 2>&1";
  const Result readelf = Shell(cmd);
  const std::string& text = readelf.output;
  ASSERT_EQ(readelf.exit_code, 0) << text;
  ASSERT_NE(text.find("(NEEDED)"), std::string::npos) << text;  // readelf did read it
  ASSERT_NE(text.find("libmujoco"), std::string::npos) << text;
  for (const char* lib : {"OSMesa", "libav", "libsw", "LLVM", "libGL"}) {
    EXPECT_EQ(text.find(lib), std::string::npos) << lib << " in\n" << text;
  }
}

// The figures' trace: every row up to kMaxRows, then every 2nd, 4th, ... row; the exact last
// row and the exact extremes over every row, whatever was dropped.
TEST(Streaming, FigureTraceIsBoundedAndKeepsExtremesAndTheLastRow) {
  const std::vector<std::string> cols = {"t", "T", "x"};
  const std::size_t m = FigureTrace::Columns().size();
  const std::size_t kT = 13, kX = 1;  // positions of "T" and "x" in FigureTrace::Columns()
  ASSERT_EQ(FigureTrace::Columns()[kT], "T");
  ASSERT_EQ(FigureTrace::Columns()[kX], "x");
  {
    FigureTrace small(cols);
    for (int k = 0; k < 20000; ++k) {
      const double row[3] = {k * 1e-3, std::sin(k * 1.0), 1.0 * k};
      small.Row(row, 3);
    }
    EXPECT_EQ(small.stride(), 1u);
    EXPECT_EQ(small.kept().size(), 20000 * m);
    EXPECT_TRUE(std::isnan(small.kept()[2]));  // y: not in the rows
  }
  FigureTrace trace(cols);
  const int n = 50003;  // > 2 * 20000: stride 4 (rows 0, 4, ..., 50000: 12501 kept)
  double lo = INFINITY;
  for (int k = 0; k < n; ++k) {
    // A spike at an odd row that decimation drops, and a NaN that the extremes ignore.
    const double T = k == 30001 ? 1e6 : (k == 7 ? NAN : std::cos(k * 0.01));
    if (std::isfinite(T)) lo = std::min(lo, T);
    const double row[3] = {k * 1e-3, T, 2.0 * k};
    trace.Row(row, 3);
  }
  EXPECT_EQ(trace.rows_seen(), n);
  EXPECT_EQ(trace.stride(), 4u);
  ASSERT_EQ(trace.kept().size(), 12501 * m);
  for (std::size_t r = 0; r < 12501; ++r) {
    ASSERT_EQ(trace.kept()[r * m + kX], 2.0 * 4 * r) << "kept row " << r;
  }
  EXPECT_EQ(trace.last()[0], (n - 1) * 1e-3);
  EXPECT_EQ(trace.last()[kX], 2.0 * (n - 1));
  EXPECT_EQ(trace.max(kT), 1e6);  // the dropped spike still sets the extreme
  EXPECT_EQ(trace.min(kT), lo);
}

}  // namespace
}  // namespace quadsim
