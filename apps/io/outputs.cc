#include "apps/io/outputs.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/statvfs.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <streambuf>

#include "apps/io/write_error.h"

extern char** environ;

namespace quadsim {
namespace {

namespace fs = std::filesystem;

std::string TempName(const std::string& path) {
  static std::atomic<int> counter{0};
  const fs::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp." + std::to_string(getpid()) +
                             "." + std::to_string(counter++)))
      .string();
}

constexpr std::size_t kBuffer = std::size_t{1} << 20;  // bytes of CSV text held before a write

// Appends the shortest text that round-trips v.
void AppendNumber(std::string* out, double v) {
  char buf[32];
  auto res = std::to_chars(buf, buf + sizeof buf, v);
  out->append(buf, res.ptr);
}

// Short text for a number in a gnuplot script or title (6 significant digits, no NaN).
std::string FormatShort(double v) {
  if (!std::isfinite(v)) return "0";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

// One panel of a figure: curves (column, title, style) against t.
struct Curve {
  std::string column, title, style;
  double scale = 1.0;  // the curve is scale x the column (e.g. +-3 for a 3 sigma band)
};
struct Panel {
  std::string ylabel;
  std::vector<Curve> curves;
};

}  // namespace

// User text in a title of gnuplot's enhanced mode: _ ^ { } @ & ~ \ are markup, escape them.
std::string EscapeEnhanced(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string("_^{}@&~\\").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
}

namespace {

// An output stream's buffer over a file descriptor that keeps the errno of the first failed
// write (std::ofstream loses it: a full disk would be only "write failed").
class FdBuf : public std::streambuf {
 public:
  explicit FdBuf(int fd) : fd_(fd), buf_(64 * 1024, '\0') {
    setp(buf_.data(), buf_.data() + buf_.size());
  }
  int error() const { return error_; }

 protected:
  int overflow(int ch) override {
    if (Drain() != 0) return traits_type::eof();
    if (ch != traits_type::eof()) {
      *pptr() = static_cast<char>(ch);
      pbump(1);
    }
    return traits_type::not_eof(ch);
  }
  int sync() override { return Drain() == 0 ? 0 : -1; }

 private:
  int Drain() {
    const std::size_t n = static_cast<std::size_t>(pptr() - pbase());
    if (error_ == 0) error_ = WriteAllBytes(fd_, pbase(), n);
    setp(buf_.data(), buf_.data() + buf_.size());
    return error_;
  }
  int fd_;
  std::string buf_;
  int error_ = 0;
};

// Creates the temporary file of `path`, lets fill(fd) write it (returning the errno of a failed
// write, or 0), and renames it to `path`; on any failure the temporary file goes.
void WriteThroughTemp(const std::string& path, const std::function<int(int)>& fill) {
  const std::string tmp = TempName(path);
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd < 0) throw OutputError(path + ": cannot create the file: " + WriteFailureText(errno));
  int err = 0;
  try {
    err = fill(fd);
  } catch (...) {
    ::close(fd);
    std::remove(tmp.c_str());
    throw;
  }
  if (::close(fd) != 0 && err == 0) err = errno;
  if (err != 0) {
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot write: " + WriteFailureText(err));
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot rename the temporary file: " + ec.message());
  }
}

}  // namespace

void WriteFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write) {
  WriteThroughTemp(path, [&](int fd) {
    FdBuf buf(fd);
    std::ostream out(&buf);
    write(out);
    out.flush();
    return buf.error();
  });
}

void WriteFileAtomic(const std::string& path, const std::string& bytes) {
  WriteThroughTemp(path, [&](int fd) { return WriteAllBytes(fd, bytes.data(), bytes.size()); });
}

std::string GnuplotFailureText(const std::string& dir, const std::string& shown) {
  struct statvfs info;
  if (::statvfs(dir.c_str(), &info) == 0 && info.f_bavail == 0) {
    return shown + ": gnuplot could not write the figures: " + WriteFailureText(ENOSPC);
  }
  return shown + ": gnuplot failed (is gnuplot-nox installed?)";
}

bool PrepareOutputDir(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec)) throw OutputError(dir + ": exists and is not a folder");
    if (access(dir.c_str(), W_OK | X_OK) != 0) throw OutputError(dir + ": folder is not writable");
    // access() says yes to root everywhere; creating a file is the real test (procfs, sysfs,
    // read-only mounts refuse it), so an unusable folder is refused before the flight.
    const std::string probe = TempName((fs::path(dir) / "probe").string());
    std::FILE* f = std::fopen(probe.c_str(), "wb");
    if (f == nullptr) throw OutputError(dir + ": no file can be created in this folder");
    std::fclose(f);
    std::remove(probe.c_str());
    return false;
  }
  fs::create_directories(dir, ec);
  if (ec) throw OutputError(dir + ": cannot create the output folder: " + ec.message());
  return true;
}

CsvStream::CsvStream(std::string path, const std::vector<std::string>& columns, bool background)
    : path_(std::move(path)), tmp_(TempName(path_)), background_(background) {
  fd_ = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
  if (fd_ < 0) throw OutputError(path_ + ": cannot create the file: " + WriteFailureText(errno));
  buf_.reserve(kBuffer);
  for (std::size_t c = 0; c < columns.size(); ++c) {
    if (c != 0) buf_.push_back(',');
    buf_ += columns[c];
  }
  buf_ += '\n';
  if (background_) {
    blocks_ = 1;
    current_.values.reserve(kBlockRows * std::max<std::size_t>(columns.size(), 1));
    current_.widths.reserve(kBlockRows);
    writer_ = std::thread([this] { WriterLoop(); });
  }
}

CsvStream::~CsvStream() {
  StopWriter();
  if (fd_ >= 0) ::close(fd_);
  if (!committed_) std::remove(tmp_.c_str());
}

void CsvStream::Row(const double* values, std::size_t n) {
  ++rows_;
  if (!background_) {
    Format(values, n);
    return;
  }
  current_.values.insert(current_.values.end(), values, values + n);
  current_.widths.push_back(static_cast<std::uint32_t>(n));
  if (current_.widths.size() >= kBlockRows) Hand();
}

void CsvStream::Format(const double* values, std::size_t n) {
  for (std::size_t c = 0; c < n; ++c) {
    if (c) buf_ += ',';
    AppendNumber(&buf_, values[c]);
  }
  buf_ += '\n';
  if (buf_.size() > kBuffer - 4096) Flush();
}

void CsvStream::Hand() {
  if (current_.widths.empty()) return;
  std::unique_lock<std::mutex> lock(mutex_);
  queue_.push_back(std::move(current_));
  ready_.notify_one();
  // A block to fill next: a spare one, a new one while fewer than kBlocks exist, else wait.
  room_.wait(lock, [&] { return !spare_.empty() || blocks_ < kBlocks; });
  if (!spare_.empty()) {
    current_ = std::move(spare_.front());
    spare_.pop_front();
  } else {
    current_ = Block();
    ++blocks_;
  }
  current_.values.clear();
  current_.widths.clear();
}

void CsvStream::WriterLoop() {
  for (;;) {
    Block b;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      ready_.wait(lock, [&] { return !queue_.empty() || closing_; });
      if (queue_.empty()) return;  // closing, and nothing left
      b = std::move(queue_.front());
      queue_.pop_front();
    }
    const double* v = b.values.data();
    for (std::uint32_t w : b.widths) {
      if (error_ == 0) Format(v, w);
      v += w;
    }
    std::lock_guard<std::mutex> lock(mutex_);
    spare_.push_back(std::move(b));
    room_.notify_one();
  }
}

void CsvStream::StopWriter() {
  if (!writer_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closing_ = true;
  }
  ready_.notify_one();
  writer_.join();
}

void CsvStream::Flush() {
  if (error_ == 0) {
    error_ = WriteAllBytes(fd_, buf_.data(), buf_.size());  // reported by Commit; rows after
  }                                                         // a failure are dropped
  buf_.clear();
}

void CsvStream::Commit() {
  if (background_) {
    Hand();
    StopWriter();  // the writer has formatted every row
  }
  Flush();
  if (::close(fd_) != 0 && error_ == 0) error_ = errno;
  fd_ = -1;
  if (error_ != 0) {
    std::remove(tmp_.c_str());
    throw OutputError(path_ + ": cannot write: " + WriteFailureText(error_));
  }
  std::error_code ec;
  fs::rename(tmp_, path_, ec);
  if (ec) {
    std::remove(tmp_.c_str());
    throw OutputError(path_ + ": cannot rename the temporary file: " + ec.message());
  }
  committed_ = true;
}

void WriteTimeSeriesCsv(const std::string& path, const TimeSeries& ts) {
  CsvStream csv(path, ts.columns);
  const std::size_t n = ts.columns.size();
  for (std::size_t r = 0; r < ts.rows(); ++r) csv.Row(&ts.data[r * n], n);
  csv.Commit();
}

void WriteJson(const std::string& path, const nlohmann::json& j) {
  WriteFileAtomic(path, [&](std::ostream& out) { out << j.dump(2) << '\n'; });
}

FigureTrace::FigureTrace(const std::vector<std::string>& columns) : names_(Columns()) {
  if (std::find(columns.begin(), columns.end(), EstimateColumns().front()) != columns.end()) {
    names_.insert(names_.end(), EstimateColumns().begin(), EstimateColumns().end());
  }
  for (const std::string& name : names_) {
    const auto it = std::find(columns.begin(), columns.end(), name);
    src_.push_back(it == columns.end() ? -1 : static_cast<int>(it - columns.begin()));
  }
  min_.assign(src_.size(), NAN);
  max_.assign(src_.size(), NAN);
  last_.assign(src_.size(), NAN);
  kept_.reserve((kMaxRows + 1) * src_.size());
}

const std::vector<std::string>& FigureTrace::Columns() {
  static const std::vector<std::string> kColumns = {
      "t", "x", "y", "z", "phi", "theta", "psi", "x_des", "y_des", "z_des", "phi_des",
      "theta_des", "psi_des", "T", "tau_phi", "tau_theta", "tau_psi", "w1", "w2", "w3", "w4",
      "w1_des", "w2_des", "w3_des", "w4_des", "dx", "dy", "dz"};
  return kColumns;
}

const std::vector<std::string>& FigureTrace::EstimateColumns() {
  static const std::vector<std::string> kColumns = {
      "err_x",   "err_y",   "err_z",   "err_vx",   "err_vy",   "err_vz",
      "sigma_x", "sigma_y", "sigma_z", "sigma_vx", "sigma_vy", "sigma_vz"};
  return kColumns;
}

void FigureTrace::Row(const double* values, std::size_t n) {
  const std::size_t m = src_.size();
  for (std::size_t c = 0; c < m; ++c) {
    const int k = src_[c];
    const double v = k >= 0 && static_cast<std::size_t>(k) < n ? values[k] : NAN;
    last_[c] = v;
    if (std::isfinite(v)) {
      if (!(v >= min_[c])) min_[c] = v;  // also when min_ is still NaN
      if (!(v <= max_[c])) max_[c] = v;
    }
  }
  if (seen_++ % static_cast<long long>(stride_) != 0) return;
  kept_.insert(kept_.end(), last_.begin(), last_.end());
  if (kept_.size() / m > kMaxRows) {
    // Keep rows 0, 2s, 4s, ...: the even-numbered kept rows.
    std::size_t out = 0;
    for (std::size_t r = 0; r * m < kept_.size(); r += 2, ++out) {
      std::copy_n(kept_.begin() + r * m, m, kept_.begin() + out * m);
    }
    kept_.resize(out * m);
    stride_ *= 2;
  }
}

std::vector<std::string> WriteFigures(const std::string& dir, const TimeSeries& ts,
                                      const Scenario& s, const std::string& note) {
  FigureTrace trace(ts.columns);
  const std::size_t n = ts.columns.size();
  for (std::size_t r = 0; r < ts.rows(); ++r) trace.Row(&ts.data[r * n], n);
  return WriteFigures(dir, trace, s, note);
}

std::vector<std::string> WriteFigures(const std::string& dir, const FigureTrace& trace,
                                      const Scenario& s, const std::string& note) {
  std::vector<std::string> written;
  if (trace.rows_seen() < 2) return written;
  const std::vector<std::string>& cols = trace.columns();
  const std::size_t m = cols.size();
  // The plotted rows: the kept ones, and the last one when the stride skipped it.
  std::vector<double> rows = trace.kept();
  if ((trace.rows_seen() - 1) % static_cast<long long>(trace.stride()) != 0) {
    rows.insert(rows.end(), trace.last().begin(), trace.last().end());
  }
  const std::size_t n_rows = rows.size() / m;
  // gnuplot's cost grows with the points it draws, and a 1200 px wide panel shows no more than
  // its pixels: the time plots get each column's minimum and maximum over bins of rows (at most
  // kBins bins, two points each: at the bin's first time its minimum, at its last time its
  // maximum), which draws the same band as every row would, chattering included; up to
  // 2 * kBins rows they get every row. The 3D path, a smooth curve, gets at most kPathRows rows.
  constexpr std::size_t kBins = 1500, kPathRows = 2000;
  auto write_rows = [&](const std::string& path, const std::vector<double>& v) {
    std::string buf;
    for (std::size_t r = 0; r * m < v.size(); ++r) {
      for (std::size_t c = 0; c < m; ++c) {
        if (c) buf += ' ';
        const double x = v[r * m + c];
        if (std::isfinite(x)) {
          AppendNumber(&buf, x);
        } else {
          buf += "NaN";
        }
      }
      buf += '\n';
    }
    WriteFileAtomic(path, buf);
  };
  std::vector<double> envelope;
  if (n_rows <= 2 * kBins) {
    envelope = rows;
  } else {
    const std::size_t bin = (n_rows + kBins - 1) / kBins;
    envelope.reserve(2 * (n_rows / bin + 1) * m);
    for (std::size_t b0 = 0; b0 < n_rows; b0 += bin) {
      const std::size_t b1 = std::min(n_rows, b0 + bin);
      const std::size_t lo = envelope.size();
      envelope.resize(lo + 2 * m, NAN);
      double* mn = &envelope[lo];
      double* mx = &envelope[lo + m];
      mn[0] = rows[b0 * m];
      mx[0] = rows[(b1 - 1) * m];
      for (std::size_t r = b0; r < b1; ++r) {
        for (std::size_t c = 1; c < m; ++c) {
          const double x = rows[r * m + c];
          if (!std::isfinite(x)) continue;
          if (!(x >= mn[c])) mn[c] = x;
          if (!(x <= mx[c])) mx[c] = x;
        }
      }
    }
  }
  std::vector<double> path_rows;
  {
    const std::size_t step = std::max<std::size_t>(1, (n_rows + kPathRows - 1) / kPathRows);
    for (std::size_t r = 0; r < n_rows; r += step) {
      path_rows.insert(path_rows.end(), rows.begin() + r * m, rows.begin() + (r + 1) * m);
    }
    if ((n_rows - 1) % step != 0) {
      path_rows.insert(path_rows.end(), rows.end() - m, rows.end());
    }
  }
  const std::string data = TempName((fs::path(dir) / "figures.dat").string());
  const std::string path_data = TempName((fs::path(dir) / "path3d.dat").string());
  try {
    write_rows(data, envelope);
    write_rows(path_data, path_rows);
  } catch (...) {
    std::remove(data.c_str());
  std::remove(path_data.c_str());
    std::remove(path_data.c_str());
    throw;
  }
  auto index = [&](const std::string& name) {
    return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
  };
  auto col = [&](const std::string& name) {
    for (std::size_t i = 0; i < cols.size(); ++i) {
      if (cols[i] == name) return std::to_string(i + 1);  // gnuplot columns are 1-based
    }
    return std::string("0");
  };
  // A y range that shows the flight, not only its start-up spikes: the 0.5..99.5 % quantiles
  // with a margin; when real values fall outside, the panel says so (with the extremes).
  struct Range {
    bool clip = false;
    double lo = 0, hi = 0, min = 0, max = 0;
  };
  auto robust = [&](const std::vector<std::string>& names) {
    // Quantiles of the plotted rows (all rows up to FigureTrace::kMaxRows), extremes of all rows.
    std::vector<double> v;
    double lo = INFINITY, hi = -INFINITY;
    for (const auto& name : names) {
      const std::size_t c = index(name);
      if (c >= m) continue;
      for (std::size_t r = 0; r < n_rows; ++r) {
        const double x = rows[r * m + c];
        if (std::isfinite(x)) v.push_back(x);
      }
      if (std::isfinite(trace.min(c))) lo = std::min(lo, trace.min(c));
      if (std::isfinite(trace.max(c))) hi = std::max(hi, trace.max(c));
    }
    Range out;
    if (v.size() < 10) return out;
    std::sort(v.begin(), v.end());
    out.min = lo;
    out.max = hi;
    const double q0 = v[v.size() / 200], q1 = v[v.size() - 1 - v.size() / 200];
    const double span = std::max(q1 - q0, 1e-3 * std::max(std::abs(q0), std::abs(q1)) + 1e-9);
    out.lo = std::max(q0 - 0.35 * span, out.min);  // no empty band beyond the data
    out.hi = std::min(q1 + 0.35 * span, out.max);
    out.clip = out.min < out.lo || out.max > out.hi;
    return out;
  };
  const char* kActual = "lw 2 lc rgb '#d95f02'";
  const char* kDesired = "lw 2 dt (8,5) lc rgb '#1b63c6'";
  std::string title_base = EscapeEnhanced(s.name) + ": " + s.controller + ", " +
                           ToString(s.actuation) +
                           (s.mass ? ", m = " + FormatShort(*s.mass) + " kg" : "");
  if (!note.empty()) title_base += "; " + EscapeEnhanced(note);

  // One gnuplot script per figure, each the preamble and its own commands, run all at once.
  std::vector<std::string> scripts;
  std::ostringstream pre;
  pre << "set terminal pngcairo size 1200,900 enhanced font 'Sans,12'\n"
     << "set datafile missing 'NaN'\n"
     << "set grid lc rgb '#c8c8c8' lw 1\n"
     << "set key outside right top vertical box opaque spacing 1.5 width 1\n"
     << "set lmargin 12\nset rmargin 21\n"
     << "set offsets 0, 0, graph 0.08, graph 0.08\n"
     << "set xrange [0:" << FormatShort(trace.last()[index("t")]) << "]\n";
  const std::string preamble = pre.str();
  std::vector<std::pair<std::string, std::string>> renames;  // tmp -> final
  auto multi = [&](const std::string& file, const std::string& title,
                   const std::vector<Panel>& panels, bool robust_range) {
    const std::string final_path = (fs::path(dir) / file).string();
    const std::string tmp = TempName(final_path);
    renames.emplace_back(tmp, final_path);
    std::ostringstream gp;
    gp << preamble << "set output " << Quote(tmp) << "\n"
       << "set multiplot layout " << panels.size() << ",1 title " << Quote(title)
       << " font 'Sans,14'\n";
    for (std::size_t i = 0; i < panels.size(); ++i) {
      gp << "set ylabel " << Quote(panels[i].ylabel) << "\n";
      gp << "set xlabel " << (i + 1 == panels.size() ? Quote("time t [s]") : "''") << "\n";
      gp << "unset label\n";
      std::vector<std::string> names;
      for (const auto& c : panels[i].curves) names.push_back(c.column);
      const Range rg = robust_range ? robust(names) : Range{};
      if (rg.clip) {
        gp << "set yrange [" << FormatShort(rg.lo) << ":" << FormatShort(rg.hi) << "]\n"
           << "set label 1 " << Quote("clipped; range " + FormatShort(rg.min) + " .. " +
                                      FormatShort(rg.max))
           << " at graph 0.99, graph 0.06 right font 'Sans,10' tc rgb '#555555'\n";
      } else {
        gp << "set yrange [*:*]\n";
      }
      gp << "plot ";
      for (std::size_t k = 0; k < panels[i].curves.size(); ++k) {
        const Curve& c = panels[i].curves[k];
        const std::string y = c.scale == 1.0 ? col(c.column)
                                             : "(" + FormatShort(c.scale) + "*$" +
                                                   col(c.column) + ")";
        gp << (k ? ", " : "") << Quote(data) << " using 1:" << y << " with lines " << c.style
           << (c.title.empty() ? std::string(" notitle") : " title " + Quote(c.title));
      }
      gp << "\n";
    }
    gp << "unset multiplot\nunset output\n";
    scripts.push_back(gp.str());
  };

  multi("position.png", "Position and reference (" + title_base + ")",
        {{"X [m]", {{"x_des", "X_{des}", kDesired}, {"x", "X", kActual}}},
         {"Y [m]", {{"y_des", "Y_{des}", kDesired}, {"y", "Y", kActual}}},
         {"Z [m]", {{"z_des", "Z_{des}", kDesired}, {"z", "Z", kActual}}}},
        false);
  multi("attitude.png", "Attitude and desired attitude (" + title_base + ")",
        {{"roll {/Symbol f} [rad]", {{"phi_des", "{/Symbol f}_{des}", kDesired},
                                     {"phi", "{/Symbol f}", kActual}}},
         {"pitch {/Symbol q} [rad]", {{"theta_des", "{/Symbol q}_{des}", kDesired},
                                      {"theta", "{/Symbol q}", kActual}}},
         {"yaw {/Symbol y} [rad]", {{"psi_des", "{/Symbol y}_{des}", kDesired},
                                    {"psi", "{/Symbol y}", kActual}}}},
        false);
  multi("controls.png", "Control inputs (" + title_base + ")",
        {{"thrust T [N]", {{"T", "T", kActual}}},
         {"{/Symbol t}_{/Symbol f} [N m]", {{"tau_phi", "{/Symbol t}_{/Symbol f}", kActual}}},
         {"{/Symbol t}_{/Symbol q} [N m]", {{"tau_theta", "{/Symbol t}_{/Symbol q}", kActual}}},
         {"{/Symbol t}_{/Symbol y} [N m]", {{"tau_psi", "{/Symbol t}_{/Symbol y}", kActual}}}},
        true);
  std::vector<Panel> rotors;
  const bool ideal = s.actuation == ActuationMode::kIdeal;
  for (int i = 1; i <= 4; ++i) {
    const std::string w = "w" + std::to_string(i);
    const std::string sym = "{/Symbol W}_" + std::to_string(i);
    rotors.push_back({sym + " [rad/s]",
                      {{w + "_des", sym + " desired", kDesired},
                       {w, sym + (ideal ? " applied" : " actual"), kActual}}});
  }
  multi("rotors.png",
        std::string("Rotor speeds, desired and ") + (ideal ? "applied" : "actual") + " (" +
            title_base + ")",
        rotors, true);
  if (std::find(cols.begin(), cols.end(), "err_x") != cols.end()) {
    // the estimate's error against the truth inside the estimator's own +-3 sigma (an EKF; the
    // complementary filter keeps no covariance: no band)
    const char* kBand = "lw 1 lc rgb '#7f7f7f'";
    std::vector<Panel> est;
    const std::vector<std::pair<std::string, std::string>> axes = {
        {"x", "X [m]"}, {"y", "Y [m]"}, {"z", "Z [m]"},
        {"vx", "v_x [m/s]"}, {"vy", "v_y [m/s]"}, {"vz", "v_z [m/s]"}};
    for (const auto& [a, label] : axes) {
      est.push_back({"error " + label,
                     {{"sigma_" + a, "+-3{/Symbol s}", kBand, 3.0},
                      {"sigma_" + a, "", kBand, -3.0},
                      {"err_" + a, "estimate - truth", kActual}}});
    }
    multi("estimate.png",
          "Estimation error, " + s.estimator + " on " + EscapeEnhanced(s.rig) + " (" +
              title_base + ")",
          est,
          true);
  }
  if (s.wind.type != "none") {
    multi("wind.png", "Disturbance acceleration D, " + s.wind.type + " (" + title_base + ")",
          {{"D_x [m/s^2]", {{"dx", "D_x", kActual}}},
           {"D_y [m/s^2]", {{"dy", "D_y", kActual}}},
           {"D_z [m/s^2]", {{"dz", "D_z", kActual}}}},
          false);
  }
  {
    const std::string final_path = (fs::path(dir) / "path3d.png").string();
    const std::string tmp = TempName(final_path);
    renames.emplace_back(tmp, final_path);
    auto at = [&](const char* name, bool last) {
      return FormatShort(last ? trace.last()[index(name)] : rows[index(name)]);
    };
    const bool first = false, last = true;
    std::ostringstream gp;
    gp << preamble << "set terminal pngcairo size 1000,900 enhanced font 'Sans,12'\n"
       << "set output " << Quote(tmp) << "\n"
       << "set title " << Quote("3D path and reference (" + title_base + ")") << " font 'Sans,14'\n"
       << "set key inside top left box opaque spacing 1.5\n"
       << "set lmargin 2\nset rmargin 2\nset offsets 0, 0, 0, 0\nset xrange [*:*]\n"
       << "set xlabel 'X [m]' offset 0,-1\nset ylabel 'Y [m]' offset 1,-1\n"
       << "set zlabel 'Z [m]' rotate parallel\n"
       << "set view 60,35,1.15\nset view equal xy\nset ticslevel 0\n"
       << "splot " << Quote(path_data) << " using " << col("x_des") << ":" << col("y_des") << ":"
       << col("z_des") << " with lines " << kDesired << " title 'reference', "
       << Quote(path_data) << " using " << col("x") << ":" << col("y") << ":" << col("z")
       << " with lines " << kActual << " title 'flown', "
       << "'-' using 1:2:3 with points pt 7 ps 1.8 lc rgb '#1a9850' title 'start', "
       << "'-' using 1:2:3 with points pt 9 ps 2.2 lc rgb '#1b63c6' title 'reference at end', "
       << "'-' using 1:2:3 with points pt 7 ps 1.4 lc rgb '#d95f02' title 'end'\n"
       << at("x", first) << " " << at("y", first) << " " << at("z", first) << "\ne\n"
       << at("x_des", last) << " " << at("y_des", last) << " " << at("z_des", last) << "\ne\n"
       << at("x", last) << " " << at("y", last) << " " << at("z", last) << "\ne\n"
       << "unset output\n";
    scripts.push_back(gp.str());
  }
  std::vector<std::string> script_paths;
  for (const std::string& text : scripts) {
    script_paths.push_back(TempName((fs::path(dir) / "figure.gp").string()));
    WriteFileAtomic(script_paths.back(), text);
  }
  bool ok = true;
  std::vector<pid_t> pids;
  if (ok) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
    for (const std::string& path : script_paths) {
      char arg0[] = "gnuplot";
      std::string arg1 = path;
      char* argv[] = {arg0, arg1.data(), nullptr};
      pid_t pid = 0;
      if (posix_spawnp(&pid, "gnuplot", &fa, nullptr, argv, environ) != 0) {
        ok = false;
        break;
      }
      pids.push_back(pid);
    }
    posix_spawn_file_actions_destroy(&fa);
  }
  for (pid_t pid : pids) {
    int status = 0;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
    }
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) ok = false;
  }
  for (const std::string& path : script_paths) std::remove(path.c_str());
  std::remove(data.c_str());
  std::remove(path_data.c_str());
  if (!ok) {
    for (const auto& [tmp, final_path] : renames) std::remove(tmp.c_str());
    throw OutputError(GnuplotFailureText(dir, dir));
  }
  for (const auto& [tmp, final_path] : renames) {
    std::error_code ec;
    fs::rename(tmp, final_path, ec);
    if (ec) {
      std::remove(tmp.c_str());
      throw OutputError(final_path + ": cannot rename: " + ec.message());
    }
    written.push_back(final_path);
  }
  return written;
}

}  // namespace quadsim
