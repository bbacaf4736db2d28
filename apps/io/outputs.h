// Output files of a run (docs/contracts.md): timeseries.csv, metrics.json and PNG figures (gnuplot,
// pngcairo). Every file is written to a temporary name in the same folder and renamed when
// complete, so a reader never sees a half-written file.
#ifndef QUADSIM_APPS_OUTPUTS_H_
#define QUADSIM_APPS_OUTPUTS_H_

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/run/runner.h"

namespace quadsim {

// Thrown when an output cannot be written (the message names the file).
struct OutputError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Writes `path` through `path.tmp.<pid>.<n>` and rename. Throws OutputError naming `path` and
// why (a full disk as "the disk is full (No space left on device)"; apps/io/write_error.h); the
// temporary file is removed.
void WriteFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write);
void WriteFileAtomic(const std::string& path, const std::string& bytes);

// Why gnuplot failed to draw into the folder `dir` (gnuplot itself does not say): a full disk,
// "SHOWN: gnuplot could not write the figures: the disk is full (...)", else most likely a
// missing gnuplot.
std::string GnuplotFailureText(const std::string& dir, const std::string& shown);

// Creates `dir` (and parents) if needed and checks it is writable. Throws OutputError naming the
// folder. Returns true when the folder was created by this call.
bool PrepareOutputDir(const std::string& dir);

// timeseries.csv written as the flight runs: a header row of column names, then one row per
// Row() (the shortest text that reads back to the same double, SI, radians). The rows go through
// a 1 MiB buffer into a temporary file beside `path` (the same name scheme as WriteFileAtomic);
// Commit() flushes it and renames it to `path`. Destroyed without a Commit (a failed, cancelled
// or bad run) it removes the temporary file: `path` is never seen half-written, and an existing
// `path` stays whole until the new file is complete.
//
// With `background` (quadsim run), the numbers are turned into text and written by a thread of
// the stream's own, in blocks of kBlockRows rows, so the flight does not wait for it: Row()
// only copies the values. At most kBlocks blocks exist (the flight waits when the writer is that
// far behind): memory is bounded whatever the duration (about 2 MiB for 48 columns).
class CsvStream : public RowSink {
 public:
  static constexpr std::size_t kBlockRows = 2048;
  static constexpr std::size_t kBlocks = 3;
  // Creates the temporary file and writes the header. Throws OutputError naming `path`.
  CsvStream(std::string path, const std::vector<std::string>& columns, bool background = false);
  ~CsvStream() override;
  CsvStream(const CsvStream&) = delete;
  CsvStream& operator=(const CsvStream&) = delete;

  void Row(const double* values, std::size_t n) override;
  // Throws OutputError ("write failed (disk full?)", or the rename's error); the temporary file
  // is then removed.
  void Commit();
  long long rows() const { return rows_; }

 private:
  struct Block {
    std::vector<double> values;
    std::vector<std::uint32_t> widths;  // values per row
  };
  void Format(const double* values, std::size_t n);  // appends one row's text, flushing
  void Flush();
  void Hand();           // the current block to the writer thread
  void WriterLoop();
  void StopWriter();     // lets the writer finish the queue, joins it
  std::string path_, tmp_, buf_;
  int fd_ = -1;
  int error_ = 0;  // errno of the first failed write (0: none)
  bool committed_ = false;
  long long rows_ = 0;
  // Background writing.
  bool background_ = false;
  Block current_;
  std::deque<Block> queue_, spare_;
  std::size_t blocks_ = 0;  // blocks in existence (current_ included)
  bool closing_ = false;
  std::mutex mutex_;
  std::condition_variable ready_, room_;
  std::thread writer_;
};

// timeseries.csv of a whole series in memory (the bytes CsvStream writes for the same rows).
void WriteTimeSeriesCsv(const std::string& path, const TimeSeries& ts);
// metrics.json, pretty-printed.
void WriteJson(const std::string& path, const nlohmann::json& j);

// What the figures need of a run, kept as the flight runs in bounded memory: the figure columns
// (t, position, attitude and their references, T and torques, rotor speeds and commands, the
// disturbance) of every row while there are at most kMaxRows, then of every 2nd, 4th, ... row
// (the stride doubles, dropping every other kept row, whenever kMaxRows would be exceeded: a
// 1200 px wide panel shows no more, and chattering up to that rate stays visible), the last row
// exactly, and each column's exact finite minimum and maximum over every row.
class FigureTrace : public RowSink {
 public:
  static constexpr std::size_t kMaxRows = 20000;
  // `columns`: the names of the values of every Row() (TimeSeriesColumnNames() for a run).
  explicit FigureTrace(const std::vector<std::string>& columns);
  void Row(const double* values, std::size_t n) override;

  // The figure columns every trace has, in plotting order (gnuplot column i + 1).
  static const std::vector<std::string>& Columns();
  // Those of the estimation figure (estimate.png: err_* and sigma_* of x, y, z, vx, vy, vz),
  // traced after Columns() when the rows have them (a run with an estimator).
  static const std::vector<std::string>& EstimateColumns();
  // This trace's columns: Columns(), then EstimateColumns() when the rows have them.
  const std::vector<std::string>& columns() const { return names_; }
  long long rows_seen() const { return seen_; }
  std::size_t stride() const { return stride_; }
  // Kept rows (row-major, columns().size() values each; NaN for a column the rows lack).
  const std::vector<double>& kept() const { return kept_; }
  const std::vector<double>& last() const { return last_; }
  // Finite extremes over every row (NaN when a column never had a finite value).
  double min(std::size_t c) const { return min_[c]; }
  double max(std::size_t c) const { return max_[c]; }

 private:
  std::vector<std::string> names_;
  std::vector<int> src_;  // per figure column, its index in the rows (-1: absent)
  std::vector<double> kept_, last_, min_, max_;
  std::size_t stride_ = 1;
  long long seen_ = 0;
};

// The PNG figures of a run in `dir` (position, attitude, controls, rotors, path3d, and wind when
// the scenario has wind), drawn by one gnuplot process per figure, all at once. `note` (e.g.
// "diverged at t = 0.084 s") is added to every title. Returns the paths written. Throws
// OutputError when gnuplot fails (no figure is then left).
std::vector<std::string> WriteFigures(const std::string& dir, const FigureTrace& trace,
                                      const Scenario& scenario, const std::string& note = "");
// The same from a whole series in memory.
std::vector<std::string> WriteFigures(const std::string& dir, const TimeSeries& ts,
                                      const Scenario& scenario, const std::string& note = "");

// User text for a title or key entry of gnuplot's enhanced text mode: _ ^ { } @ & ~ \ are
// markup there (a study axis `control_rate` would print a subscript), so they are escaped.
std::string EscapeEnhanced(const std::string& s);

}  // namespace quadsim

#endif  // QUADSIM_APPS_OUTPUTS_H_
