#include "apps/study/study_compare.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include <nlohmann/json.hpp>

#include "apps/io/data_dir.h"
#include "apps/io/outputs.h"
#include "apps/run/runner.h"
#include "controller/sim/metrics.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

// A shipped file (scenario, gains) is named by its path in the data folder
// (apps/scenarios/circle.yaml), so a table does not carry the folder of the machine it was made
// on; any other file as given.
std::string ShownPath(const std::string& file) {
  std::error_code ec;
  const fs::path data = fs::weakly_canonical(DataDir(), ec);
  if (ec || data.empty()) return file;
  const fs::path f = fs::weakly_canonical(file, ec);
  if (ec) return file;
  const fs::path rel = f.lexically_relative(data);
  if (rel.empty() || *rel.begin() == "..") return file;
  return rel.generic_string();
}

std::string Num17(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

std::string G10(double v) {
  if (!std::isfinite(v)) return "";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

// Thesis Table 5-5 (circle, 1.5 kg): IAE X, Y, Z, phi, theta, psi.
struct ThesisRow {
  const char* controller;
  double iae[6];
};
constexpr ThesisRow kTable55[] = {
    {"bsc", {0.8836, 0.8651, 2.2646, 0.0002, 0.0002, 0.1150}},
    {"smc", {0.4619, 0.4508, 4.3914, 0.0789, 0.0783, 0.0797}},
    {"bsmc", {0.2785, 0.3222, 1.9418, 0.0078, 0.0052, 0.0386}},
};

std::string DefaultGains(const std::string& law) {
  const fs::path dir = fs::path(DefaultGainsPath()).parent_path();
  return (dir / (law == "bsmc" ? "thesis.yaml" : law + ".yaml")).string();
}

// A copy of the trace keeping one row every `stride` (and the last).
TimeSeries Decimate(const TimeSeries& ts, std::size_t stride) {
  TimeSeries out;
  out.columns = ts.columns;
  const std::size_t n = ts.columns.size(), rows = ts.rows();
  for (std::size_t r = 0; r < rows; ++r) {
    if (r % stride != 0 && r + 1 != rows) continue;
    out.data.insert(out.data.end(), ts.data.begin() + r * n, ts.data.begin() + (r + 1) * n);
  }
  return out;
}

}  // namespace

std::vector<CompareRun> PrepareCompare(const CompareSpec& spec) {
  const std::string base = spec.scenario.empty() ? ScenarioDir() + "/circle.yaml" : spec.scenario;
  struct Item {
    std::string name, law, gains;
    double mass;
    std::string plugin = "";  // a loaded law: the `controller=` value (gains = its library)
  };
  std::vector<Item> items = {
      {"BSMC", "bsmc", spec.gains_bsmc.empty() ? DefaultGains("bsmc") : spec.gains_bsmc, spec.mass},
      {"SMC", "smc", spec.gains_smc.empty() ? DefaultGains("smc") : spec.gains_smc, spec.mass},
      {"BSC", "bsc", spec.gains_bsc.empty() ? DefaultGains("bsc") : spec.gains_bsc, spec.mass},
  };
  if (spec.heavy_mass > 0) {
    items.push_back({"SMC " + G10(spec.heavy_mass) + " kg", "smc", items[1].gains,
                     spec.heavy_mass});
  }
  const char* kOption[] = {"--gains-bsmc", "--gains-smc", "--gains-bsc"};
  for (int i = 0; i < 3; ++i) {
    std::error_code ec;
    if (!fs::exists(items[i].gains, ec)) {
      throw ScenarioError(std::string("compare: key '") + kOption[i] +
                          "': file not found: " + items[i].gains);
    }
    if (!fs::is_regular_file(items[i].gains, ec)) {
      throw ScenarioError(std::string("compare: key '") + kOption[i] +
                          "': not a regular file: " + items[i].gains);
    }
  }
  // Paths given on the command line are relative to the working folder: made absolute here so
  // that the base scenario does not resolve them again against its own folder.
  for (auto& it : items) it.gains = fs::absolute(it.gains).lexically_normal().string();
  std::vector<std::size_t> held = {0, 1, 2};
  for (const std::string& arg : spec.laws) {
    // LIB[,name=value...]
    std::vector<std::string> parts;
    std::size_t start = 0;
    while (true) {
      const std::size_t comma = arg.find(',', start);
      parts.push_back(arg.substr(start, comma == std::string::npos ? comma : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    const std::string where = "compare: key '--law': '" + arg + "': ";
    std::error_code ec;
    if (parts[0].empty() || !fs::is_regular_file(parts[0], ec)) {
      throw ScenarioError(where + "file not found: " + parts[0]);
    }
    std::string error;
    const std::shared_ptr<const LawLibrary> law =
        LawLibrary::Load(fs::absolute(parts[0]).lexically_normal().string(), &error);
    if (!law) throw ScenarioError(where + error);
    std::map<std::string, double> params;
    for (std::size_t i = 1; i < parts.size(); ++i) {
      const std::size_t eq = parts[i].find('=');
      char* end = nullptr;
      const double v = eq == std::string::npos ? NAN : std::strtod(parts[i].c_str() + eq + 1, &end);
      if (eq == std::string::npos || end == parts[i].c_str() + eq + 1 || *end != '\0') {
        throw ScenarioError(where + "expected name=number, got '" + parts[i] + "'");
      }
      params[parts[i].substr(0, eq)] = v;
    }
    std::vector<double> values;
    if (!law->Resolve(params, &values, &error)) throw ScenarioError(where + error);
    std::string name = law->name();
    for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    held.push_back(items.size());
    items.push_back({name, law->name(), law->path(), spec.mass, LawChoiceYaml(*law, params)});
  }
  std::vector<CompareRun> runs;
  const std::size_t n_stage = items.size();
  if (spec.hold) {
    for (std::size_t i : held) {
      Item h = items[i];
      h.name += " (hold)";
      items.push_back(h);
    }
  }
  for (std::size_t k = 0; k < items.size(); ++k) {
    const Item& it = items[k];
    std::vector<std::string> ov = {"controller=" + it.law, "gains=" + it.gains,
                                   "gains_override=~", "switching=~", "mass=" + Num17(it.mass)};
    if (!it.plugin.empty()) ov[0] = "controller=" + it.plugin, ov[1] = "gains=~";
    if (!spec.actuation.empty()) ov.push_back("actuation=" + spec.actuation);
    if (spec.duration > 0) ov.push_back("duration=" + Num17(spec.duration));
    CompareRun r;
    r.name = it.name;
    r.controller = it.law;
    r.mass = it.mass;
    r.gains_file = it.gains;
    r.hold = k >= n_stage;
    if (r.hold) {
      // a digital controller sampled every step: control_rate = 1/dt, no delay
      const double dt = LoadScenario(base, ov).dt;
      ov.push_back("control_rate=" + Num17(1.0 / dt));
      ov.push_back("control_delay=0");
    }
    r.scenario = LoadScenario(base, ov);
    ValidateScenario(r.scenario);
    runs.push_back(std::move(r));
  }
  return runs;
}

void RunCompare(std::vector<CompareRun>* runs, const CompareSpec& spec, int threads) {
  // with a library law among the runs every run flies in a child (FlyOptions::Isolation)
  bool library = false;
  for (const CompareRun& r : *runs) library = library || r.scenario.law != nullptr;
  ParallelFor(static_cast<int>(runs->size()), threads, [&](int i) {
    FlyOptions o;
    o.plant = (*runs)[i].hold ? StudyPlant::kAnalytic : spec.plant;
    o.trace_dt = 1e-12;  // every step: chattering lives at the step rate
    o.time_limit = spec.time_limit;
    if (library) o.isolation = FlyOptions::Isolation::kAll;
    (*runs)[i].flight = Fly((*runs)[i].scenario, o);
  });
}

std::string CompareCsv(const std::vector<CompareRun>& runs, StudyPlant plant) {
  std::ostringstream os;
  os << "controller,law,mass,plant,controller_timing,gains,status,status_time";
  for (int c = 0; c < kNumChannels; ++c) os << ",iae_" << ChannelName(c);
  os << ",iae_total,chattering_T,chattering_tau_phi,chattering_tau_theta,chattering_tau_psi,"
        "peak_rotor_speed,time_saturated\n";
  for (const auto& r : runs) {
    const Flight& f = r.flight;
    os << CsvField(r.name) << "," << r.controller << "," << G10(r.mass) << ","
       << (r.hold ? "analytic" : ToString(plant)) << ","
       << (r.hold                         ? std::string("zero-order hold")
           : r.scenario.control_rate > 0.0 ? G10(r.scenario.control_rate) + " Hz"
                                           : std::string("every RK4 stage"))
       << ","
       << CsvField(ShownPath(r.gains_file)) << "," << f.status << ","
       << (f.status_time >= 0 ? G10(f.status_time) : "");
    for (int c = 0; c < kNumChannels; ++c) os << "," << G10(f.iae[c]);
    os << "," << G10(f.iae_total());
    for (int k = 0; k < 4; ++k) os << "," << G10(f.chattering[k]);
    os << "," << G10(f.peak_rotor_speed) << "," << G10(f.time_saturated) << "\n";
  }
  for (const auto& t : kTable55) {
    os << "thesis " << t.controller << "," << t.controller << ",1.5,,,thesis Table 5-5,,";
    double sum = 0;
    for (double v : t.iae) {
      os << "," << v;
      sum += v;
    }
    os << "," << G10(sum) << ",,,,,,\n";
  }
  return os.str();
}

std::string CompareMarkdown(const CompareSpec& spec, const std::vector<CompareRun>& runs) {
  std::ostringstream md;
  const Scenario& s0 = runs.front().scenario;
  md << "# BSMC vs SMC vs BSC (thesis §5.5, Table 5-5)\n\n"
     << "Trajectory `" << s0.trajectory << "` from `" << ShownPath(s0.file) << "`, "
     << G10(s0.duration)
     << " s, " << ToString(s0.actuation) << " actuation, " << ToString(spec.plant)
     << " plant, dt " << G10(s0.dt) << " s.\n\n"
     << "| controller | mass [kg] | status | IAE X | IAE Y | IAE Z | IAE φ | IAE θ | IAE ψ | "
        "IAE total | chattering T [N/s] | τφ [N·m/s] | τθ [N·m/s] | τψ [N·m/s] | "
        "peak Ω [rad/s] |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  auto row = [&](const CompareRun& r) {
    const Flight& f = r.flight;
    std::string status = ToString(f.status);
    if (!f.ok()) status += " at " + FormatFixed(f.status_time, 2) + " s";
    md << "| " << r.name << " | " << G10(r.mass) << " | " << status;
    for (int c = 0; c < kNumChannels; ++c) md << " | " << FormatFixed(f.iae[c], 4);
    md << " | " << FormatFixed(f.iae_total(), 4);
    for (int k = 0; k < 4; ++k) md << " | " << FormatFixed(f.chattering[k], k == 0 ? 1 : 3);
    md << " | " << FormatFixed(f.peak_rotor_speed, 1) << " |\n";
  };
  for (const auto& r : runs) {
    if (!r.hold) row(r);
  }
  bool any_hold = false;
  for (const auto& r : runs) any_hold = any_hold || r.hold;
  if (any_hold) {
    md << "\nThe same " << (spec.laws.empty() ? "three" : "laws")
       << " with a digital controller: evaluated once per step and held over the "
          "step (zero-order hold at " << G10(1.0 / s0.dt) << " Hz), analytic plant. With the "
          "controller evaluated at every RK4 stage (above, docs/reproduction.md), a sign() switching term "
          "switches between the stages of a step, so the logged first-stage inputs look smooth "
          "and their chattering index is small; under the hold the switching shows step by "
          "step:\n\n"
       << "| controller | mass [kg] | status | IAE X | IAE Y | IAE Z | IAE φ | IAE θ | IAE ψ | "
          "IAE total | chattering T [N/s] | τφ [N·m/s] | τθ [N·m/s] | τψ [N·m/s] | "
          "peak Ω [rad/s] |\n"
       << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& r : runs) {
      if (r.hold) row(r);
    }
  }
  md << "\nThesis Table 5-5 (circle, 1.5 kg; the thesis gives no chattering index):\n\n"
     << "| controller | IAE X | IAE Y | IAE Z | IAE φ | IAE θ | IAE ψ | IAE total |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& t : kTable55) {
    double sum = 0;
    md << "| " << t.controller;
    for (double v : t.iae) {
      md << " | " << FormatFixed(v, 4);
      sum += v;
    }
    md << " | " << FormatFixed(sum, 4) << " |\n";
  }
  md << "\nThe chattering index is the total variation per second of each control input over the "
        "run (docs/metrics.md). Gains: ";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (i >= 3 && (runs[i].hold || !runs[i].scenario.law)) continue;
    md << (i ? ", " : "") << runs[i].name << " `" << ShownPath(runs[i].gains_file) << "`";
    if (runs[i].scenario.law) {
      md << " (loaded law";
      for (const auto& [k, v] : runs[i].scenario.law_params) md << ", " << k << " " << G10(v);
      md << ")";
    }
  }
  md << ".\n";
  return md.str();
}

std::vector<std::string> WriteCompareOutputs(const std::string& dir, const CompareSpec& spec,
                                             const std::vector<CompareRun>& runs) {
  std::vector<std::string> files;
  const std::string md_path = (fs::path(dir) / "compare.md").string();
  const std::string md = CompareMarkdown(spec, runs);
  WriteFileAtomic(md_path, md);
  files.push_back(md_path);
  const std::string csv_path = (fs::path(dir) / "compare.csv").string();
  const std::string csv = CompareCsv(runs, spec.plant);
  WriteFileAtomic(csv_path, csv);
  files.push_back(csv_path);
  nlohmann::json j;
  j["plant"] = ToString(spec.plant);
  j["runs"] = nlohmann::json::array();
  for (const auto& r : runs) {
    nlohmann::json m = FlightJson(r.flight);
    m["name"] = r.name;
    m["controller"] = r.controller;
    m["mass"] = r.mass;
    m["gains_file"] = r.gains_file;
    m["gains"] = r.scenario.gains.ToParamMap();
    j["runs"].push_back(m);
  }
  const std::string json_path = (fs::path(dir) / "compare.json").string();
  WriteJson(json_path, j);
  files.push_back(json_path);

  // Figures. The nominal three (same mass) and, separately, SMC at both masses.
  const double dt = runs.front().scenario.dt;
  const std::size_t stride = std::max<std::size_t>(1, static_cast<std::size_t>(std::llround(0.01 / dt)));
  std::vector<TimeSeries> coarse;
  coarse.reserve(runs.size());
  for (const auto& r : runs) coarse.push_back(Decimate(r.flight.trace, stride));
  std::vector<OverlayCurve> nominal, nominal_full, smc_masses, hold_full;
  const CompareRun* smc_hold = nullptr;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (runs[i].flight.trace.rows() < 2) continue;
    std::string title = runs[i].name;
    if (!runs[i].flight.ok()) title += " (" + std::string(ToString(runs[i].flight.status)) + ")";
    if (runs[i].hold) {
      hold_full.push_back({title, &runs[i].flight.trace});
      if (runs[i].controller == "smc") smc_hold = &runs[i];
      continue;
    }
    if (i < 3 || runs[i].scenario.law) {
      nominal.push_back({title, &coarse[i]});
      nominal_full.push_back({title, &runs[i].flight.trace});
    }
    if (runs[i].controller == "smc") {
      smc_masses.push_back({"SMC " + G10(runs[i].mass) + " kg" +
                                (runs[i].flight.ok() ? "" : " (" + std::string(ToString(runs[i].flight.status)) + ")"),
                            &coarse[i]});
    }
  }
  const std::string where = ", circle " + G10(spec.mass) + " kg, " +
                            ToString(runs.front().scenario.actuation) + ", " +
                            ToString(spec.plant);
  auto path = [&](const char* name) { return (fs::path(dir) / name).string(); };
  if (!nominal.empty()) {
    WriteOverlayFigure(path("compare_position.png"),
                       "BSMC vs SMC vs BSC: translational subsystem (thesis Fig. 5.37)" + where,
                       nominal, PositionPanels());
    WriteOverlayFigure(path("compare_attitude.png"),
                       "BSMC vs SMC vs BSC: rotational subsystem (thesis Fig. 5.38)" + where,
                       nominal, AttitudePanels());
    WritePath3dFigure(path("compare_path3d.png"),
                      "BSMC vs SMC vs BSC: circle in 3D (thesis Fig. 5.39)" + where, nominal);
    WriteOverlayFigure(path("compare_controls.png"),
                       "Control inputs, every step" + where, nominal_full, ControlPanels());
    std::ostringstream zt;
    zt << "Control inputs, every step, zoom " << spec.zoom_t0 << "-" << spec.zoom_t1
       << " s (chattering)" << where;
    WriteOverlayFigure(path("compare_controls_zoom.png"), zt.str(), nominal_full,
                       ControlPanels(), spec.zoom_t0, spec.zoom_t1);
    files.insert(files.end(), {path("compare_position.png"), path("compare_attitude.png"),
                               path("compare_path3d.png"), path("compare_controls.png"),
                               path("compare_controls_zoom.png")});
  }
  if (smc_masses.size() > 1) {
    WriteOverlayFigure(path("smc_mass.png"),
                       "SMC for different masses (thesis Fig. 5.40), circle, " +
                           std::string(ToString(runs.front().scenario.actuation)),
                       smc_masses, PositionPanels());
    files.push_back(path("smc_mass.png"));
  }
  if (!hold_full.empty()) {
    const std::string hw = ", circle " + G10(spec.mass) + " kg, " +
                           ToString(runs.front().scenario.actuation) +
                           ", analytic, zero-order hold";
    std::ostringstream zt;
    zt << "Control inputs of a held (digital) controller, zoom " << spec.zoom_t0 << "-"
       << spec.zoom_t1 << " s" << hw;
    WriteOverlayFigure(path("compare_controls_hold_zoom.png"), zt.str(), hold_full,
                       ControlPanels(), spec.zoom_t0, spec.zoom_t1);
    files.push_back(path("compare_controls_hold_zoom.png"));
  }
  if (smc_hold != nullptr) {
    std::vector<OverlayCurve> smc = {{"SMC (hold)", &smc_hold->flight.trace}};
    WriteOverlayFigure(path("smc_controls.png"),
                       "Control inputs from SMC, held controller, every step (thesis Fig. 5.41)",
                       smc, ControlPanels());
    files.push_back(path("smc_controls.png"));
  } else if (runs.size() > 1 && runs[1].flight.trace.rows() > 1) {
    std::vector<OverlayCurve> smc = {{"SMC", &runs[1].flight.trace}};
    WriteOverlayFigure(path("smc_controls.png"),
                       "Control inputs from SMC, every step (thesis Fig. 5.41)" + where, smc,
                       ControlPanels());
    files.push_back(path("smc_controls.png"));
  }
  return files;
}

}  // namespace quadsim
