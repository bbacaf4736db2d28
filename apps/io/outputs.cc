#include "apps/io/outputs.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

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

// User text in a title of gnuplot's enhanced mode: _ ^ { } @ & ~ \ are markup, escape them.
std::string EscapeEnhanced(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (std::string("_^{}@&~\\").find(c) != std::string::npos) out += '\\';
    out += c;
  }
  return out;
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
};
struct Panel {
  std::string ylabel;
  std::vector<Curve> curves;
};

}  // namespace

void WriteFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write) {
  const std::string tmp = TempName(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw OutputError(path + ": cannot create the file");
    try {
      write(out);
    } catch (...) {
      out.close();
      std::remove(tmp.c_str());
      throw;
    }
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw OutputError(path + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot rename the temporary file: " + ec.message());
  }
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

void WriteTimeSeriesCsv(const std::string& path, const TimeSeries& ts) {
  WriteFileAtomic(path, [&](std::ostream& out) {
    std::string line;
    for (std::size_t c = 0; c < ts.columns.size(); ++c) {
      line += (c ? "," : "") + ts.columns[c];
    }
    line += '\n';
    out << line;
    const std::size_t n = ts.columns.size();
    std::string buf;
    buf.reserve(1 << 20);
    for (std::size_t r = 0; r < ts.rows(); ++r) {
      for (std::size_t c = 0; c < n; ++c) {
        if (c) buf += ',';
        AppendNumber(&buf, ts.data[r * n + c]);
      }
      buf += '\n';
      if (buf.size() > (1 << 20) - 4096) {
        out << buf;
        buf.clear();
      }
    }
    out << buf;
  });
}

void WriteJson(const std::string& path, const nlohmann::json& j) {
  WriteFileAtomic(path, [&](std::ostream& out) { out << j.dump(2) << '\n'; });
}

std::vector<std::string> WriteFigures(const std::string& dir, const TimeSeries& ts,
                                      const Scenario& s, const std::string& note) {
  std::vector<std::string> written;
  if (ts.rows() < 2) return written;
  // The columns the figures use, in the data file's order.
  const std::vector<std::string> cols = {
      "t", "x", "y", "z", "phi", "theta", "psi", "x_des", "y_des", "z_des", "phi_des",
      "theta_des", "psi_des", "T", "tau_phi", "tau_theta", "tau_psi", "w1", "w2", "w3", "w4",
      "w1_des", "w2_des", "w3_des", "w4_des", "dx", "dy", "dz"};
  std::vector<int> src;
  for (const auto& c : cols) src.push_back(ts.Index(c));
  // At most ~20000 rows: a 1200 px wide panel shows no more, and chattering up to that rate
  // stays visible (a coarser stride would alias it away).
  const std::size_t stride = std::max<std::size_t>(1, (ts.rows() + 19999) / 20000);
  const std::string data = TempName((fs::path(dir) / "figures.dat").string());
  {
    std::ofstream out(data);
    if (!out) throw OutputError(data + ": cannot create the figure data");
    std::string buf;
    const std::size_t n = ts.columns.size();
    for (std::size_t r = 0; r < ts.rows(); r += stride) {
      for (std::size_t c = 0; c < src.size(); ++c) {
        if (c) buf += ' ';
        const double v = src[c] >= 0 ? ts.data[r * n + src[c]] : NAN;
        if (std::isfinite(v)) {
          AppendNumber(&buf, v);
        } else {
          buf += "NaN";
        }
      }
      buf += '\n';
    }
    out << buf;
    if (!out) throw OutputError(data + ": cannot write the figure data");
  }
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
    std::vector<double> v;
    for (const auto& name : names) {
      const int c = ts.Index(name);
      if (c < 0) continue;
      for (std::size_t r = 0; r < ts.rows(); ++r) {
        const double x = ts.At(r, c);
        if (std::isfinite(x)) v.push_back(x);
      }
    }
    Range out;
    if (v.size() < 10) return out;
    std::sort(v.begin(), v.end());
    out.min = v.front();
    out.max = v.back();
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

  std::ostringstream gp;
  gp << "set terminal pngcairo size 1200,900 enhanced font 'Sans,12'\n"
     << "set datafile missing 'NaN'\n"
     << "set grid lc rgb '#c8c8c8' lw 1\n"
     << "set key outside right top vertical box opaque spacing 1.5 width 1\n"
     << "set lmargin 12\nset rmargin 21\n"
     << "set offsets 0, 0, graph 0.08, graph 0.08\n"
     << "set xrange [0:" << FormatShort(ts.At(ts.rows() - 1, ts.Index("t"))) << "]\n";
  std::vector<std::pair<std::string, std::string>> renames;  // tmp -> final
  auto multi = [&](const std::string& file, const std::string& title,
                   const std::vector<Panel>& panels, bool robust_range) {
    const std::string final_path = (fs::path(dir) / file).string();
    const std::string tmp = TempName(final_path);
    renames.emplace_back(tmp, final_path);
    gp << "set output " << Quote(tmp) << "\n"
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
        gp << (k ? ", " : "") << Quote(data) << " using 1:" << col(c.column) << " with lines "
           << c.style << " title " << Quote(c.title);
      }
      gp << "\n";
    }
    gp << "unset multiplot\nunset output\nunset label\nset yrange [*:*]\n";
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
    const std::size_t last = ts.rows() - 1;
    auto at = [&](const char* name, std::size_t row) { return FormatShort(ts.At(row, ts.Index(name))); };
    gp << "set terminal pngcairo size 1000,900 enhanced font 'Sans,12'\n"
       << "set output " << Quote(tmp) << "\n"
       << "set title " << Quote("3D path and reference (" + title_base + ")") << " font 'Sans,14'\n"
       << "set key inside top left box opaque spacing 1.5\n"
       << "set lmargin 2\nset rmargin 2\nset offsets 0, 0, 0, 0\nset xrange [*:*]\n"
       << "set xlabel 'X [m]' offset 0,-1\nset ylabel 'Y [m]' offset 1,-1\n"
       << "set zlabel 'Z [m]' rotate parallel\n"
       << "set view 60,35,1.15\nset view equal xy\nset ticslevel 0\n"
       << "splot " << Quote(data) << " using " << col("x_des") << ":" << col("y_des") << ":"
       << col("z_des") << " with lines " << kDesired << " title 'reference', "
       << Quote(data) << " using " << col("x") << ":" << col("y") << ":" << col("z")
       << " with lines " << kActual << " title 'flown', "
       << "'-' using 1:2:3 with points pt 7 ps 1.8 lc rgb '#1a9850' title 'start', "
       << "'-' using 1:2:3 with points pt 9 ps 2.2 lc rgb '#1b63c6' title 'reference at end', "
       << "'-' using 1:2:3 with points pt 7 ps 1.4 lc rgb '#d95f02' title 'end'\n"
       << at("x", 0) << " " << at("y", 0) << " " << at("z", 0) << "\ne\n"
       << at("x_des", last) << " " << at("y_des", last) << " " << at("z_des", last) << "\ne\n"
       << at("x", last) << " " << at("y", last) << " " << at("z", last) << "\ne\n"
       << "unset output\n";
  }
  const std::string script = TempName((fs::path(dir) / "figures.gp").string());
  {
    std::ofstream out(script);
    out << gp.str();
    if (!out) throw OutputError(script + ": cannot write the gnuplot script");
  }
  const std::string cmd = "gnuplot " + Quote(script) + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  std::remove(script.c_str());
  std::remove(data.c_str());
  if (rc != 0) {
    for (const auto& [tmp, final_path] : renames) std::remove(tmp.c_str());
    throw OutputError(dir + ": gnuplot failed (is gnuplot-nox installed?)");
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
