#include "apps/outputs.h"

#include <unistd.h>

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
                                      const Scenario& s) {
  std::vector<std::string> written;
  if (ts.rows() < 2) return written;
  // Decimated data file for gnuplot (at most ~5000 rows: plenty for a 1200 px wide figure).
  const std::size_t stride = std::max<std::size_t>(1, ts.rows() / 5000);
  const std::string data = TempName((fs::path(dir) / "figures.dat").string());
  {
    std::ofstream out(data);
    if (!out) throw OutputError(data + ": cannot create the figure data");
    std::string buf;
    const std::size_t n = ts.columns.size();
    for (std::size_t r = 0; r < ts.rows(); r += stride) {
      for (std::size_t c = 0; c < n; ++c) {
        if (c) buf += ' ';
        const double v = ts.data[r * n + c];
        if (std::isfinite(v)) {
          AppendNumber(&buf, v);
        } else {
          buf += "NaN";
        }
      }
      buf += '\n';
    }
    out << buf;
  }
  auto col = [&](const std::string& name) {
    const int i = ts.Index(name);
    return std::to_string(i + 1);  // gnuplot columns are 1-based
  };
  const char* kActual = "lw 2 lc rgb '#d95f02'";
  const char* kDesired = "lw 2 dt 2 lc rgb '#1b63c6'";
  const std::string title_base = s.name + " - " + s.controller + ", " + ToString(s.actuation);

  std::ostringstream gp;
  gp << "set terminal pngcairo size 1200,900 enhanced font 'Sans,11'\n"
     << "set datafile missing 'NaN'\nset grid\nset key top right box opaque\n";
  std::vector<std::pair<std::string, std::string>> renames;  // tmp -> final
  auto multi = [&](const std::string& file, const std::string& title,
                   const std::vector<Panel>& panels) {
    const std::string final_path = (fs::path(dir) / file).string();
    const std::string tmp = TempName(final_path);
    renames.emplace_back(tmp, final_path);
    gp << "set output " << Quote(tmp) << "\n"
       << "set multiplot layout " << panels.size() << ",1 title " << Quote(title) << "\n";
    for (std::size_t i = 0; i < panels.size(); ++i) {
      gp << "set ylabel " << Quote(panels[i].ylabel) << "\n";
      gp << "set xlabel " << (i + 1 == panels.size() ? Quote("time t [s]") : "''") << "\n";
      gp << "plot ";
      for (std::size_t k = 0; k < panels[i].curves.size(); ++k) {
        const Curve& c = panels[i].curves[k];
        gp << (k ? ", " : "") << Quote(data) << " using 1:" << col(c.column) << " with lines "
           << c.style << " title " << Quote(c.title);
      }
      gp << "\n";
    }
    gp << "unset multiplot\nunset output\n";
  };

  multi("position.png", "Position vs reference (" + title_base + ")",
        {{"X [m]", {{"x", "X", kActual}, {"x_des", "X_{des}", kDesired}}},
         {"Y [m]", {{"y", "Y", kActual}, {"y_des", "Y_{des}", kDesired}}},
         {"Z [m]", {{"z", "Z", kActual}, {"z_des", "Z_{des}", kDesired}}}});
  multi("attitude.png", "Attitude vs desired (" + title_base + ")",
        {{"roll {/Symbol f} [rad]", {{"phi", "{/Symbol f}", kActual},
                                     {"phi_des", "{/Symbol f}_{des}", kDesired}}},
         {"pitch {/Symbol q} [rad]", {{"theta", "{/Symbol q}", kActual},
                                      {"theta_des", "{/Symbol q}_{des}", kDesired}}},
         {"yaw {/Symbol y} [rad]", {{"psi", "{/Symbol y}", kActual},
                                    {"psi_des", "{/Symbol y}_{des}", kDesired}}}});
  multi("controls.png", "Control inputs (" + title_base + ")",
        {{"thrust T [N]", {{"T", "T", kActual}}},
         {"{/Symbol t}_{/Symbol f} [N m]", {{"tau_phi", "{/Symbol t}_{/Symbol f}", kActual}}},
         {"{/Symbol t}_{/Symbol q} [N m]", {{"tau_theta", "{/Symbol t}_{/Symbol q}", kActual}}},
         {"{/Symbol t}_{/Symbol y} [N m]", {{"tau_psi", "{/Symbol t}_{/Symbol y}", kActual}}}});
  std::vector<Panel> rotors;
  for (int i = 1; i <= 4; ++i) {
    const std::string w = "w" + std::to_string(i);
    rotors.push_back({"{/Symbol W}_" + std::to_string(i) + " [rad/s]",
                      {{w, "{/Symbol W}_" + std::to_string(i) + " actual", kActual},
                       {w + "_des", "{/Symbol W}_" + std::to_string(i) + " desired", kDesired}}});
  }
  multi("rotors.png", "Rotor speeds, desired and actual (" + title_base + ")", rotors);
  if (s.wind.type != "none") {
    multi("wind.png", "Disturbance acceleration D (" + s.wind.type + ")",
          {{"D_x [m/s^2]", {{"dx", "D_x", kActual}}},
           {"D_y [m/s^2]", {{"dy", "D_y", kActual}}},
           {"D_z [m/s^2]", {{"dz", "D_z", kActual}}}});
  }
  {
    const std::string final_path = (fs::path(dir) / "path3d.png").string();
    const std::string tmp = TempName(final_path);
    renames.emplace_back(tmp, final_path);
    gp << "set terminal pngcairo size 1000,900 enhanced font 'Sans,11'\n"
       << "set output " << Quote(tmp) << "\n"
       << "set title " << Quote("3D path with reference (" + title_base + ")") << "\n"
       << "set xlabel 'X [m]'\nset ylabel 'Y [m]'\nset zlabel 'Z [m]' rotate parallel\n"
       << "set view 60,30\nset ticslevel 0\n"
       << "splot " << Quote(data) << " using " << col("x_des") << ":" << col("y_des") << ":"
       << col("z_des") << " with lines " << kDesired << " title 'reference', " << Quote(data)
       << " using " << col("x") << ":" << col("y") << ":" << col("z") << " with lines "
       << kActual << " title 'flown'\nunset output\n";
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
