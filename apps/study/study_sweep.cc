#include "apps/study/study_sweep.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <mutex>
#include <set>
#include <sstream>

#include "apps/io/outputs.h"
#include "apps/run/runner.h"
#include "controller/sim/metrics.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

const char* kAxisNames[] = {"mass", "wind", "controller", "actuation", "seed"};

std::string G10(double v) {
  if (std::isnan(v)) return "";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

std::string Num17(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

// File-name-safe text.
std::string Sanitize(const std::string& s) {
  std::string out;
  for (char c : s) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '.' || c == '-' || c == '_';
    out += ok ? c : '_';
  }
  return out;
}

// ---- axis values from the file

AxisValue MassValue(InputReader& r, const std::string& key, const YAML::Node& n) {
  const double m = r.ToNumber(key, n);
  if (!(m > 0)) r.Fail(key, n, "masses must be > 0 kg");
  return {n.Scalar(), {"mass=" + n.Scalar()}, ""};
}

AxisValue WindValue(InputReader& r, const std::string& key, const YAML::Node& n) {
  if (n.IsScalar()) {
    const std::string name = n.Scalar();
    if (name == "none") return {"none", {"wind={type: none}"}, ""};
    Eigen::Vector3d a;
    if (!ThesisWind(name, &a)) {
      r.Fail(key, n, "'" + name + "' is not a wind level (none, thesis1, thesis2, thesis3, "
                         "thesis; or a wind map as in a scenario)");
    }
    std::ostringstream os;
    os << "wind={type: gust, amplitude: [" << a.x() << ", " << a.y() << ", " << a.z()
       << "], omega: 0.1, phase: [0, 0, 0]}";
    return {name == "thesis" ? "thesis3" : name, {os.str()}, ""};
  }
  if (!n.IsMap()) r.Fail(key, n, "expected a wind level name or a wind map");
  YAML::Node copy = YAML::Clone(n);
  std::string label;
  if (copy["label"]) {
    label = r.ToScalar(key + ".label", copy["label"]);
    copy.remove("label");
  } else {
    label = YamlFlow(copy);
  }
  // relative csv paths are relative to the sweep file
  if (copy["csv"] && copy["csv"].IsScalar()) {
    copy["csv"] = fs::absolute(r.Resolve(copy["csv"].Scalar())).lexically_normal().string();
  }
  return {label, {"wind=" + YamlFlow(copy)}, ""};
}

AxisValue ControllerValue(InputReader& r, const std::string& key, const YAML::Node& n,
                          const std::string& base_controller) {
  std::string name, gains, label;
  if (n.IsScalar()) {
    name = n.Scalar();
  } else if (n.IsMap()) {
    InputReader e = r.Sub(n, key);
    YAML::Node cn = e.Get("controller");
    if (!cn.IsDefined()) e.Fail("controller", n, "required (bsmc, smc or bsc)");
    name = e.ToScalar("controller", cn);
    // Absolute: the path is resolved once, against the sweep file's folder; the base scenario
    // must not resolve it again against its own.
    gains = e.ExistingFile("gains");
    if (!gains.empty()) gains = fs::absolute(gains).lexically_normal().string();
    label = e.String("label", "");
    e.Finish();
  } else {
    r.Fail(key, n, "expected a controller name or {controller, gains, label}");
  }
  if (name != "bsmc" && name != "smc" && name != "bsc") {
    r.Fail(key, n, "'" + name + "' is not one of: bsmc, smc, bsc");
  }
  AxisValue v;
  v.label = !label.empty() ? label
            : gains.empty() ? name
                            : name + "(" + fs::path(gains).stem().string() + ")";
  v.overrides.push_back("controller=" + name);
  if (!gains.empty()) {
    v.overrides.push_back("gains=" + gains);
    v.overrides.push_back("gains_override=~");
  } else if (name != base_controller) {
    v.overrides.push_back("gains=~");
    v.overrides.push_back("gains_override=~");
  }
  return v;
}

AxisValue ActuationValue(InputReader& r, const std::string& key, const YAML::Node& n) {
  const std::string a = r.ToScalar(key, n);
  if (a != "ideal" && a != "bldc") r.Fail(key, n, "'" + a + "' is not one of: ideal, bldc");
  return {a, {"actuation=" + a}, ""};
}

// "FILE:LINE: key 'grid.K': " (or "FILE: --set ...: key ...: ") for a node of the grid: the
// reader's own message prefix, so that later errors name the place exactly as the reader would.
std::string Origin(const InputReader& r, const std::string& key, const YAML::Node& n) {
  try {
    r.Fail(key, n, "");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// A key axis: `grid: {"a.b": [v0, v1, ...]}`, each value applied as `--set a.b=v` (a YAML
// scalar, list or map). The key is checked when every grid point is parsed (ExpandGrid).
bool DottedKey(const std::string& key) {
  return !key.empty() && key.front() != '.' && key.back() != '.' &&
         key.find("..") == std::string::npos;
}

SweepAxis KeyAxis(InputReader& g, const std::string& key) {
  SweepAxis ax;
  ax.name = key;
  ax.swept = true;
  ax.key_axis = true;
  YAML::Node n = g.Get(key);
  if (!DottedKey(key)) g.Fail(key, n, "not a scenario key (dotted names, e.g. wind.sigma)");
  if (!n.IsSequence()) {
    g.Fail(key, n, "expected a list of values, got " + InputReader::Describe(n) +
                       " (one value that is itself a list: [[...]])");
  }
  if (n.size() == 0) g.Fail(key, n, "empty list");
  for (std::size_t i = 0; i < n.size(); ++i) {
    const YAML::Node v = n[i];
    const std::string k = key + "[" + std::to_string(i) + "]";
    if (!v.IsDefined() || v.IsNull()) g.Fail(k, v, "has no value");
    AxisValue av;
    av.label = v.IsScalar() ? v.Scalar() : YamlFlow(v);
    av.overrides.push_back(key + "=" + YamlFlow(v));
    av.origin = Origin(g, k, v);
    for (const AxisValue& prev : ax.values) {
      if (prev.label == av.label) g.Fail(key, n, "the value '" + av.label + "' is listed twice");
    }
    ax.values.push_back(std::move(av));
  }
  return ax;
}

// One entry of `montecarlo.draw`: KEY: {uniform: [a, b]} | {normal: [mean, sd]} |
// {lognormal: [mu, sigma]} | {integer: [a, b]}, optionally with `size: n` (a list of n draws).
DrawSpec ReadDraw(InputReader& d, const std::string& key) {
  DrawSpec ds;
  ds.key = key;
  YAML::Node n = d.Get(key);
  if (!DottedKey(key)) d.Fail(key, n, "not a scenario key (dotted names, e.g. mismatch.mass)");
  ds.origin = Origin(d, key, n);
  const std::string kinds = "one of {uniform: [a, b]}, {normal: [mean, sd]}, "
                            "{lognormal: [mu, sigma]}, {integer: [a, b]}";
  if (!n.IsMap()) d.Fail(key, n, "expected a distribution, " + kinds + ", got " + InputReader::Describe(n));
  InputReader m = d.Sub(n, key);
  const char* names[] = {"uniform", "normal", "lognormal", "integer"};
  const Distribution::Kind kind_of[] = {Distribution::Kind::kUniform, Distribution::Kind::kNormal,
                                        Distribution::Kind::kLognormal,
                                        Distribution::Kind::kInteger};
  int found = -1;
  for (int i = 0; i < 4; ++i) {
    if (!m.Has(names[i])) continue;
    if (found >= 0) {
      m.Fail(names[i], m.node()[names[i]],
             std::string("one distribution per key (also '") + names[found] + "')");
    }
    found = i;
  }
  ds.dist.size = static_cast<int>(m.Integer("size", 1, 1, 64));
  m.Finish();
  if (found < 0) d.Fail(key, n, "no distribution: expected " + kinds);
  const std::string name = names[found];
  const YAML::Node pn = m.node()[name];
  const Eigen::VectorXd p = m.ToVector(name, pn, 2);
  ds.dist.kind = kind_of[found];
  ds.dist.p0 = p[0];
  ds.dist.p1 = p[1];
  // |z| of the normal draws is at most 8.7 (53-bit uniforms): 9 sd bound every value.
  switch (ds.dist.kind) {
    case Distribution::Kind::kUniform:
      if (!(p[0] < p[1])) m.Fail(name, pn, "needs a < b");
      break;
    case Distribution::Kind::kNormal:
      if (!(p[1] > 0)) m.Fail(name, pn, "the standard deviation must be > 0");
      if (!(std::abs(p[0]) + 9 * p[1] < 1e300)) m.Fail(name, pn, "values would overflow");
      break;
    case Distribution::Kind::kLognormal:
      if (!(p[1] > 0)) m.Fail(name, pn, "sigma must be > 0");
      if (!(std::abs(p[0]) + 9 * p[1] < 700)) {
        m.Fail(name, pn, "exp(mu + 9 sigma) would overflow (|mu| + 9 sigma must be < 700)");
      }
      break;
    case Distribution::Kind::kInteger:
      for (int i = 0; i < 2; ++i) {
        if (p[i] != std::floor(p[i]) || std::abs(p[i]) > 9007199254740992.0) {
          m.Fail(name, pn, "bounds must be integers (|n| <= 2^53)");
        }
      }
      if (!(p[0] <= p[1])) m.Fail(name, pn, "needs a <= b");
      break;
  }
  return ds;
}

AxisValue SeedValue(InputReader& r, const std::string& key, const YAML::Node& n) {
  long long v = 0;
  if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v) || v < 0) {
    r.Fail(key, n, "seeds must be integers >= 0");
  }
  return {n.Scalar(), {"seed=" + n.Scalar()}, ""};
}

// Labels of the non-overlay axes with more than one value, for figure names and titles.
std::string GroupName(const SweepSpec& spec, const SweepRun& r, int skip, const char* sep,
                      const char* eq) {
  std::string g;
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (static_cast<int>(a) == skip || spec.axes[a].values.size() < 2) continue;
    g += (g.empty() ? "" : sep) + spec.axes[a].name + eq + r.values[a];
  }
  return g;
}

std::string WindColumn(const Scenario& s) {
  if (s.wind.type == "none") return "none";
  if (s.wind.type == "gust" || s.wind.type == "constant") {
    std::ostringstream os;
    os << s.wind.type << "(" << s.wind.amplitude.x() << " " << s.wind.amplitude.y() << " "
       << s.wind.amplitude.z() << ")";
    return os.str();
  }
  return s.wind.type;
}

// The folder the base scenario's relative paths resolve against (as LoadScenario's).
std::string BaseDir(const SweepSpec& spec) {
  const fs::path dir = fs::path(spec.base_file).parent_path();
  return dir.empty() ? std::string(".") : dir.string();
}

// A grid point's refusal `what` rethrown at the place of the study file that caused it.
// `value_index`: the point's value per axis, so that an error caused by a key axis's value is
// reported at that value's line of the study file.
// `draws`: a Monte-Carlo sample's values (per spec.montecarlo.draws), likewise reported at the
// draw's line.
[[noreturn]] void RethrowPoint(const SweepSpec& spec, const std::string& what,
                               const std::string& label, const std::vector<int>& value_index,
                               const std::vector<std::string>& draws) {
  for (std::size_t i = 0; i < draws.size(); ++i) {
    const DrawSpec& ds = spec.montecarlo.draws[i];
    const std::string from = spec.base_file + ": --set " + ds.key + "=" + draws[i] + ": ";
    if (what.rfind(from, 0) == 0) {
      throw ScenarioError(ds.origin + "grid point '" + label + "' (drawn " + ds.key + "=" +
                          draws[i] + "): " + what.substr(from.size()));
    }
  }
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (!spec.axes[a].key_axis) continue;
    const AxisValue& v = spec.axes[a].values[value_index[a]];
    const std::string from = spec.base_file + ": --set " + v.overrides.front() + ": ";
    if (what.rfind(from, 0) == 0) {
      throw ScenarioError(v.origin + "grid point '" + label + "': " + what.substr(from.size()));
    }
  }
  throw ScenarioError(spec.file + ": grid point '" + label + "': " + what);
}

// A grid point's scenario, read (not validated: ValidateScenarios).
Scenario ParsePoint(const SweepSpec& spec, const std::vector<std::string>& overrides,
                    const std::string& label, const std::vector<int>& value_index,
                    const std::vector<std::string>& draws = {}) {
  try {
    return ParseScenario(spec.base_text, spec.base_file, BaseDir(spec), overrides,
                         BaseDir(spec));
  } catch (const ScenarioError& e) {
    RethrowPoint(spec, e.what(), label, value_index, draws);
  }
}

// A grid point's scenario, read and validated.
Scenario LoadPoint(const SweepSpec& spec, const std::vector<std::string>& overrides,
                   const std::string& label, const std::vector<int>& value_index,
                   const std::vector<std::string>& draws = {}) {
  Scenario s = ParsePoint(spec, overrides, label, value_index, draws);
  try {
    ValidateScenario(s);
  } catch (const ScenarioError& e) {
    RethrowPoint(spec, e.what(), label, value_index, draws);
  }
  return s;
}

// Thesis load claims (§5.4, §6.1): BSMC 18 kg (12 kg with the largest wind), SMC 10, BSC 13.
}  // namespace

std::string ThesisLoadClaim(const std::string& controller, const std::string& wind) {
  if (wind == "none") {
    if (controller == "bsmc") return "18";
    if (controller == "smc") return "10";
    if (controller == "bsc") return "13";
  }
  if (wind == "thesis3" && controller == "bsmc") return "12";
  return "";
}

bool ThesisWind(const std::string& name, Eigen::Vector3d* a) {
  if (name == "thesis1") {
    *a = Eigen::Vector3d(0.5, 1.5, 3.5);
  } else if (name == "thesis2") {
    *a = Eigen::Vector3d(1, 2, 4);
  } else if (name == "thesis3" || name == "thesis") {
    *a = Eigen::Vector3d(2, 3, 5);
  } else {
    return false;
  }
  return true;
}

SweepSpec ParseSweepSpec(const std::string& text, const std::string& file, const std::string& dir,
                         const std::vector<std::string>& overrides) {
  InputReader r = InputReader::Parse(text, file, dir, overrides);
  SweepSpec spec;
  spec.file = file;
  {
    YAML::Node n = r.Get("base");
    if (!n.IsDefined()) r.Fail("base", r.node(), "required (the base scenario file)");
    spec.base_file = r.ExistingFile("base");
  }
  if (r.Has("set")) {
    InputReader st = r.Child("set");
    const YAML::Node& set = st.node();
    for (const std::string& k : st.Keys()) {
      st.Get(k);
      spec.base_overrides.push_back(k + "=" + YamlFlow(set[k]));
    }
  }
  Scenario base;
  try {
    spec.base_text = ReadInputFile(spec.base_file, "scenario file");
    base = ParseScenario(spec.base_text, spec.base_file, BaseDir(spec), spec.base_overrides,
                         BaseDir(spec));
  } catch (const ScenarioError& e) {
    r.Fail("base", r.node()["base"], e.what());
  }
  {
    r.Get("plant");
    ParseStudyPlant(r.Choice("plant", "mujoco", {"mujoco", "analytic"}), &spec.plant);
  }
  spec.final_window = r.Number("final_window", spec.final_window, 1e-6, 1.0);

  const bool has_envelope = r.Has("envelope");
  std::map<std::string, YAML::Node> grid_nodes;
  InputReader* grid_reader = nullptr;
  std::unique_ptr<InputReader> g;
  if (r.Has("grid")) {
    g = std::make_unique<InputReader>(r.Child("grid"));
    grid_reader = g.get();
  }
  for (const char* axis : kAxisNames) {
    SweepAxis ax;
    ax.name = axis;
    if (grid_reader != nullptr && grid_reader->Has(axis)) {
      ax.swept = true;
      YAML::Node n = grid_reader->Get(axis);
      if (has_envelope && ax.name == "mass") {
        grid_reader->Fail(axis, n, "not allowed with 'envelope' (the envelope searches the mass)");
      }
      std::vector<YAML::Node> items;
      if (n.IsSequence()) {
        if (n.size() == 0) grid_reader->Fail(axis, n, "empty list");
        for (std::size_t i = 0; i < n.size(); ++i) items.push_back(n[i]);
      } else {
        items.push_back(n);
      }
      for (std::size_t i = 0; i < items.size(); ++i) {
        const std::string key = n.IsSequence() ? std::string(axis) + "[" + std::to_string(i) + "]"
                                               : std::string(axis);
        const YAML::Node& v = items[i];
        if (ax.name == "mass") {
          ax.values.push_back(MassValue(*grid_reader, key, v));
        } else if (ax.name == "wind") {
          ax.values.push_back(WindValue(*grid_reader, key, v));
        } else if (ax.name == "controller") {
          ax.values.push_back(ControllerValue(*grid_reader, key, v, base.controller));
        } else if (ax.name == "actuation") {
          ax.values.push_back(ActuationValue(*grid_reader, key, v));
        } else {
          ax.values.push_back(SeedValue(*grid_reader, key, v));
        }
      }
      for (std::size_t i = 0; i < ax.values.size(); ++i) {
        for (std::size_t j = 0; j < i; ++j) {
          if (ax.values[i].label == ax.values[j].label) {
            grid_reader->Fail(axis, n, "the value '" + ax.values[i].label + "' is listed twice");
          }
        }
      }
    } else {
      // Not swept: the base scenario's value, no override.
      std::string label;
      if (ax.name == "mass") {
        label = base.mass ? G10(*base.mass) : "model";
      } else if (ax.name == "wind") {
        label = base.wind.type == "none" ? "none" : "base";
      } else if (ax.name == "controller") {
        label = base.controller;
      } else if (ax.name == "actuation") {
        label = ToString(base.actuation);
      } else {
        label = std::to_string(base.seed);
      }
      ax.values.push_back({label, {}, ""});
    }
    spec.axes.push_back(std::move(ax));
  }
  if (grid_reader != nullptr) {
    // Every other key of the grid is a scenario key (dotted), in the file's order.
    for (const std::string& key : grid_reader->Keys()) {
      if (std::find(std::begin(kAxisNames), std::end(kAxisNames), key) != std::end(kAxisNames)) {
        continue;
      }
      spec.axes.push_back(KeyAxis(*grid_reader, key));
    }
    grid_reader->Finish();
    // The grid is expanded in memory and flown point by point: bounded up front.
    double flights = 1;
    for (const auto& ax : spec.axes) flights *= static_cast<double>(ax.values.size());
    if (flights > static_cast<double>(kMaxSweepFlights)) {
      r.Fail("grid", r.node()["grid"],
             "the grid has " + G10(flights) + " flights, above the limit of " +
                 std::to_string(kMaxSweepFlights) + " flights per sweep");
    }
  }

  {
    YAML::Node n = r.Get("figures");
    if (n.IsDefined() && n.IsScalar()) {
      spec.figures = r.Bool("figures", true);
    } else if (n.IsDefined()) {
      InputReader f = r.Child("figures");
      spec.figures = f.Bool("enabled", true);
      YAML::Node on = f.Get("overlay");
      std::vector<std::string> names = {""};
      for (const SweepAxis& ax : spec.axes) names.push_back(ax.name);
      spec.overlay = f.Choice("overlay", "", names);
      if (has_envelope && spec.overlay == "mass") f.Fail("overlay", on, "no mass axis in an envelope");
      spec.trace_dt = f.Number("trace_dt", spec.trace_dt, 1e-6, 10.0);
      spec.max_figure_groups = static_cast<int>(f.Integer("max_groups", 24, 0, 10000));
      f.Finish();
    }
  }
  if (has_envelope) {
    InputReader e = r.Child("envelope");
    spec.envelope.enabled = true;
    spec.envelope.min = e.Number("min", spec.envelope.min, 1e-6, 1000.0);
    spec.envelope.max = e.Number("max", spec.envelope.max, 1e-6, 1000.0);
    spec.envelope.resolution = e.Number("resolution", spec.envelope.resolution, 1e-6, 1000.0);
    spec.envelope.final_error = e.Number("final_error", spec.envelope.final_error, 0.0, 1e9);
    if (!(spec.envelope.max > spec.envelope.min)) {
      e.Fail("max", e.node()["max"], "must be above 'min'");
    }
    const double steps = (spec.envelope.max - spec.envelope.min) / spec.envelope.resolution;
    if (steps > 1e7) e.Fail("resolution", e.node()["resolution"], "more than 1e7 grid masses");
    e.Finish();
  }
  if (r.Has("montecarlo")) {
    YAML::Node mn = r.Get("montecarlo");
    if (has_envelope) r.Fail("montecarlo", mn, "not with 'envelope' (one study per file)");
    InputReader mc = r.Child("montecarlo");
    MonteCarloSpec& m = spec.montecarlo;
    m.enabled = true;
    if (!mc.Has("samples")) mc.Fail("samples", mn, "required (flights per grid cell)");
    m.samples = mc.Integer("samples", 1, 1, kMaxSweepFlights);
    m.seed = static_cast<std::uint64_t>(
        mc.Integer("seed", 1, 0, std::numeric_limits<long long>::max()));
    if (!mc.Has("draw")) mc.Fail("draw", mn, "required (KEY: {uniform: [a, b]}, ...)");
    InputReader d = mc.Child("draw");
    for (const std::string& key : d.Keys()) {
      m.draws.push_back(ReadDraw(d, key));
      for (const SweepAxis& ax : spec.axes) {
        if (ax.swept && ax.name == key) {
          d.Fail(key, d.node()[key], "also a grid axis: a key is either swept or drawn");
        }
      }
    }
    if (m.draws.empty()) mc.Fail("draw", mn["draw"], "no key to draw");
    d.Finish();
    mc.Finish();
    double flights = static_cast<double>(m.samples);
    for (const auto& ax : spec.axes) flights *= static_cast<double>(ax.values.size());
    if (flights > static_cast<double>(kMaxSweepFlights)) {
      mc.Fail("samples", mn["samples"],
              "grid cells x samples = " + G10(flights) + " flights, above the limit of " +
                  std::to_string(kMaxSweepFlights) + " flights per sweep");
    }
    // One row per flight and a summary per cell: no traces are kept, no figures drawn.
    spec.figures = false;
  }
  r.Finish();
  return spec;
}

SweepSpec LoadSweepSpec(const std::string& path, const std::vector<std::string>& overrides) {
  InputReader probe = InputReader::Load(path, {}, "study file");
  std::ifstream in(path);
  std::stringstream buf;
  buf << in.rdbuf();
  return ParseSweepSpec(buf.str(), path, probe.dir(), overrides);
}

std::vector<SweepRun> ExpandGrid(const SweepSpec& spec, int threads) {
  std::vector<SweepRun> runs;
  std::vector<std::vector<std::string>> point_overrides;  // per run
  std::vector<int> idx(spec.axes.size(), 0);
  for (;;) {
    SweepRun run;
    run.index = static_cast<int>(runs.size());
    run.value_index = idx;
    std::vector<std::string> overrides = spec.base_overrides;
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      const AxisValue& v = spec.axes[a].values[idx[a]];
      run.values.push_back(v.label);
      if (spec.axes[a].swept) {
        run.label += (run.label.empty() ? "" : " ") + spec.axes[a].name + "=" + v.label;
      }
      overrides.insert(overrides.end(), v.overrides.begin(), v.overrides.end());
    }
    if (run.label.empty()) run.label = "base";
    if (spec.montecarlo.enabled) {
      const int cell = static_cast<int>(runs.size() / spec.montecarlo.samples);
      const std::string cell_label = run.label == "base" ? "" : run.label + " ";
      for (long long k = 0; k < spec.montecarlo.samples; ++k) {
        SweepRun mr = run;
        mr.index = static_cast<int>(runs.size());
        mr.cell = cell;
        mr.sample = k;
        mr.draws = DrawSample(spec.montecarlo, k);
        mr.label = cell_label + "sample=" + std::to_string(k);
        std::vector<std::string> ov = overrides;
        for (std::size_t i = 0; i < mr.draws.size(); ++i) {
          ov.push_back(spec.montecarlo.draws[i].key + "=" + mr.draws[i]);
        }
        point_overrides.push_back(std::move(ov));
        runs.push_back(std::move(mr));
      }
    } else {
      point_overrides.push_back(std::move(overrides));
      runs.push_back(std::move(run));
    }
    // next index (last axis fastest)
    int a = static_cast<int>(spec.axes.size()) - 1;
    while (a >= 0 && ++idx[a] == static_cast<int>(spec.axes[a].values.size())) idx[a--] = 0;
    if (a < 0) break;
  }
  // Every point read before any flies, in parallel (~0.5 ms each): the error reported is the
  // first in grid order, on any thread count (ParallelFor rethrows the lowest index's).
  ParallelFor(static_cast<int>(runs.size()), threads, [&](int i) {
    SweepRun& r = runs[i];
    r.scenario = ParsePoint(spec, point_overrides[i], r.label, r.value_index, r.draws);
  });
  // Then validated, in parallel, each distinct model once (a MuJoCo model copy per point
  // otherwise); the error is again the first in grid order.
  std::vector<const Scenario*> scenarios;
  scenarios.reserve(runs.size());
  for (const SweepRun& r : runs) scenarios.push_back(&r.scenario);
  ValidateScenarios(scenarios, threads, [&](int i, const ScenarioError& e) {
    RethrowPoint(spec, e.what(), runs[i].label, runs[i].value_index, runs[i].draws);
  });
  for (SweepRun& r : runs) r.mass = StudyPlantAirframe(r.scenario).mass;
  return runs;
}

namespace {

FlyOptions SweepFlyOptions(const SweepSpec& spec, bool trace) {
  FlyOptions o;
  o.plant = spec.plant;
  o.final_window = spec.final_window;
  o.final_error = true;
  o.trace_dt = trace ? spec.trace_dt : 0.0;
  o.time_limit = spec.time_limit;
  return o;
}

// Thread-safe progress counter.
class ProgressCounter {
 public:
  ProgressCounter(int total, const SweepProgressFn& fn) : total_(total), fn_(fn) {}
  void Add(int n = 1) {
    if (!fn_) return;
    std::lock_guard<std::mutex> lock(mu_);
    done_ += n;
    fn_({done_, total_, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_)
                            .count()});
  }
  void SetTotal(int total) { total_ = total; }

 private:
  int total_, done_ = 0;
  SweepProgressFn fn_;
  std::mutex mu_;
  std::chrono::steady_clock::time_point t0_ = std::chrono::steady_clock::now();
};

// The axis drawn in one figure: figures.overlay, else the first swept axis (-1: none).
int OverlayAxis(const SweepSpec& spec) {
  for (std::size_t a = 0; a < spec.axes.size(); ++a) {
    if (spec.overlay.empty() ? spec.axes[a].values.size() > 1 : spec.axes[a].name == spec.overlay) {
      return static_cast<int>(a);
    }
  }
  return -1;
}

// The runs whose trace a figure draws: those of the first figures.max_groups figure groups
// (WriteSweepOutputs draws no more). Only they keep a trace, so that the memory of a large
// sweep with figures stays that of the figures (a trace per flight was ~0.3 MB for 20 s: 40,000
// flights held GBs).
std::vector<bool> DrawnRuns(const SweepSpec& spec, const std::vector<SweepRun>& runs) {
  std::vector<bool> drawn(runs.size(), false);
  if (!spec.figures) return drawn;
  const int overlay = OverlayAxis(spec);
  std::set<std::string> groups;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string g = GroupName(spec, runs[i], overlay, "_", "-");
    if (groups.count(g) == 0) {
      if (static_cast<int>(groups.size()) >= spec.max_figure_groups) continue;
      groups.insert(g);
    }
    drawn[i] = true;
  }
  return drawn;
}

}  // namespace

std::vector<SweepRun> RunSweep(const SweepSpec& spec, int threads,
                               const SweepProgressFn& progress) {
  std::vector<SweepRun> runs = ExpandGrid(spec, threads);
  ProgressCounter counter(static_cast<int>(runs.size()), progress);
  const std::vector<bool> drawn = DrawnRuns(spec, runs);
  FlyOptions traced = SweepFlyOptions(spec, true), untraced = SweepFlyOptions(spec, false);
  // a grid that flies a library law anywhere flies every point in a child (FlyOptions)
  for (const SweepRun& r : runs) {
    if (r.scenario.law) traced.isolation = untraced.isolation = FlyOptions::Isolation::kAll;
  }
  ParallelFor(static_cast<int>(runs.size()), threads, [&](int i) {
    runs[i].flight = Fly(runs[i].scenario, drawn[i] ? traced : untraced);
    counter.Add();
  });
  return runs;
}

double GridMass(double min, double resolution, long long i) {
  return std::round((min + static_cast<double>(i) * resolution) * 1e9) / 1e9;
}

MassLimit BisectMassLimit(double min, double max, double resolution,
                          const std::function<bool(double)>& tracks) {
  MassLimit r;
  const long long n = std::llround((max - min) / resolution);
  auto probe = [&](long long i) {
    const double m = GridMass(min, resolution, i);
    const bool ok = tracks(m);
    r.probed.push_back(m);
    r.tracked.push_back(ok);
    return ok;
  };
  if (!probe(0)) {
    r.first_fail = GridMass(min, resolution, 0);
    return r;
  }
  if (probe(n)) {
    r.limit = GridMass(min, resolution, n);
    return r;
  }
  long long lo = 0, hi = n;  // tracks at lo, fails at hi
  while (hi - lo > 1) {
    const long long mid = lo + (hi - lo) / 2;
    if (probe(mid)) {
      lo = mid;
    } else {
      hi = mid;
    }
  }
  r.limit = GridMass(min, resolution, lo);
  r.first_fail = GridMass(min, resolution, hi);
  return r;
}

MassLimit ScanMassLimit(double min, double max, double resolution,
                        const std::function<bool(double)>& tracks) {
  MassLimit r;
  const long long n = std::llround((max - min) / resolution);
  for (long long i = 0; i <= n; ++i) {
    const double m = GridMass(min, resolution, i);
    const bool ok = tracks(m);
    r.probed.push_back(m);
    r.tracked.push_back(ok);
    if (!ok) {
      r.first_fail = m;
      return r;
    }
    r.limit = m;
  }
  return r;
}

bool Tracks(const EnvelopeSpec& e, const Flight& f) {
  if (!f.ok()) return false;
  if (e.final_error > 0 && !(f.final_error <= e.final_error)) return false;
  return true;
}

std::vector<EnvelopeRow> RunEnvelope(const SweepSpec& spec, int threads,
                                     const SweepProgressFn& progress) {
  // Combinations of the non-mass axes (the mass axis has the single base value).
  std::vector<SweepRun> combos = ExpandGrid(spec, threads);
  std::vector<EnvelopeRow> rows(combos.size());
  const EnvelopeSpec& e = spec.envelope;
  const long long n = std::llround((e.max - e.min) / e.resolution);
  const int per = 2 + static_cast<int>(std::ceil(std::log2(std::max<long long>(n, 1))));
  ProgressCounter counter(static_cast<int>(combos.size()) * per, progress);
  const FlyOptions o = SweepFlyOptions(spec, false);
  // Check every combination loads at the extreme masses before anything flies.
  for (const SweepRun& c : combos) {
    for (double m : {e.min, e.max}) {
      std::vector<std::string> ov = spec.base_overrides;
      for (std::size_t a = 0; a < spec.axes.size(); ++a) {
        const auto& v = spec.axes[a].values[c.value_index[a]].overrides;
        ov.insert(ov.end(), v.begin(), v.end());
      }
      ov.push_back("mass=" + Num17(m));
      LoadPoint(spec, ov, c.label + " mass=" + G10(m), c.value_index);
    }
  }
  ParallelFor(static_cast<int>(combos.size()), threads, [&](int ci) {
    const SweepRun& c = combos[ci];
    EnvelopeRow& row = rows[ci];
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      if (spec.axes[a].name != "mass") row.values.push_back(c.values[a]);
    }
    row.label = c.label == "base" ? "" : c.label;
    std::vector<std::string> ov = spec.base_overrides;
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      const auto& v = spec.axes[a].values[c.value_index[a]].overrides;
      ov.insert(ov.end(), v.begin(), v.end());
    }
    row.limit = BisectMassLimit(e.min, e.max, e.resolution, [&](double m) {
      SweepRun probe = c;
      std::vector<std::string> pov = ov;
      pov.push_back("mass=" + Num17(m));
      probe.scenario = LoadPoint(spec, pov, c.label + " mass=" + G10(m), c.value_index);
      probe.mass = m;
      probe.values[0] = G10(m);
      probe.label = (row.label.empty() ? "" : row.label + " ") + "mass=" + G10(m);
      probe.flight = Fly(probe.scenario, o);
      const bool ok = Tracks(e, probe.flight);
      row.probes.push_back(std::move(probe));
      counter.Add();
      return ok;
    });
  });
  // Number the probes in a fixed order (combination-major, probing order).
  int index = 0;
  for (auto& row : rows) {
    for (auto& p : row.probes) p.index = index++;
  }
  return rows;
}

std::string SweepCsv(const SweepSpec& spec, const std::vector<SweepRun>& runs) {
  std::ostringstream os;
  os << "run,label,mass,wind,controller,actuation,seed";
  for (const SweepAxis& ax : spec.axes) {
    if (ax.key_axis) os << "," << CsvField(ax.name);
  }
  if (spec.montecarlo.enabled) {
    os << ",sample";
    // a drawn key named like a fixed column (seed, mass) gets "drawn_": no two columns share
    // a name (the fixed column keeps what the flight flew, the same value)
    static const std::set<std::string> kFixed = {"run",        "label",     "mass", "wind",
                                                 "controller", "actuation", "seed"};
    for (const DrawSpec& ds : spec.montecarlo.draws) {
      os << "," << CsvField(kFixed.count(ds.key) > 0 ? "drawn_" + ds.key : ds.key);
    }
  }
  os << ",status,status_time,status_reason,t_end";
  for (int c = 0; c < kNumChannels; ++c) os << ",iae_" << ChannelName(c);
  os << ",iae_total,chattering_T,chattering_tau_phi,chattering_tau_theta,chattering_tau_psi,"
        "peak_rotor_speed,time_saturated,final_error\n";
  for (const SweepRun& r : runs) {
    const Flight& f = r.flight;
    const Scenario& s = r.scenario;
    const std::string wind = spec.axes[1].values.size() > 1 || spec.axes[1].values[0].label != "base"
                                 ? r.values[1]
                                 : WindColumn(s);
    os << r.index << "," << CsvField(r.label) << "," << G10(r.mass) << "," << CsvField(wind)
       << "," << CsvField(r.values[2]) << "," << ToString(s.actuation) << "," << s.seed;
    for (std::size_t a = 0; a < spec.axes.size(); ++a) {
      if (spec.axes[a].key_axis) os << "," << CsvField(r.values[a]);
    }
    if (spec.montecarlo.enabled) {
      os << "," << r.sample;
      for (const std::string& v : r.draws) os << "," << CsvField(v);
    }
    os << "," << f.status << "," << (f.status_time >= 0 ? G10(f.status_time) : "") << ","
       << CsvField(f.status_reason) << "," << G10(f.t_end);
    for (int c = 0; c < kNumChannels; ++c) os << "," << G10(f.iae[c]);
    os << "," << G10(f.iae_total());
    for (int k = 0; k < 4; ++k) os << "," << G10(f.chattering[k]);
    os << "," << G10(f.peak_rotor_speed) << "," << G10(f.time_saturated) << ","
       << G10(f.final_error) << "\n";
  }
  return os.str();
}

namespace {

nlohmann::json RunJson(const SweepSpec& spec, const SweepRun& r) {
  nlohmann::json j;
  j["run"] = r.index;
  j["label"] = r.label;
  nlohmann::json axes = nlohmann::json::object();
  for (std::size_t a = 0; a < spec.axes.size(); ++a) axes[spec.axes[a].name] = r.values[a];
  j["axes"] = axes;
  if (spec.montecarlo.enabled) {
    j["sample"] = r.sample;
    nlohmann::json draws = nlohmann::json::object();
    for (std::size_t i = 0; i < r.draws.size(); ++i) {
      draws[spec.montecarlo.draws[i].key] = r.draws[i];
    }
    j["draws"] = draws;
  }
  j["mass"] = r.mass;
  j["controller"] = r.scenario.controller;
  j["actuation"] = ToString(r.scenario.actuation);
  j["seed"] = r.scenario.seed;
  j["wind"] = WindColumn(r.scenario);
  j["base"] = spec.base_file;
  j["plant"] = ToString(spec.plant);
  nlohmann::json m = FlightJson(r.flight);
  m.erase("wall_time");  // tables must not depend on the machine or the thread count
  j["metrics"] = m;
  j["gains"] = r.scenario.gains.ToParamMap();
  return j;
}

void WriteRunFiles(const std::string& dir, const SweepSpec& spec,
                   const std::vector<SweepRun>& runs, std::vector<std::string>* files) {
  const std::string csv = (fs::path(dir) / "runs.csv").string();
  const std::string text = SweepCsv(spec, runs);
  WriteFileAtomic(csv, text);
  files->push_back(csv);
  const fs::path rdir = fs::path(dir) / "runs";
  PrepareOutputDir(rdir.string());
  // Files of an earlier sweep into the same folder would mix with these: remove NNNN.json.
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(rdir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() >= 9 && name.substr(name.size() - 5) == ".json" &&
        std::all_of(name.begin(), name.end() - 5, [](char c) { return c >= '0' && c <= '9'; })) {
      fs::remove(entry.path(), ec);
    }
  }
  for (const SweepRun& r : runs) {
    char name[32];
    std::snprintf(name, sizeof name, "%04d.json", r.index);
    WriteJson((rdir / name).string(), RunJson(spec, r));
  }
  files->push_back(rdir.string() + "/NNNN.json (" + std::to_string(runs.size()) + " files)");
}

}  // namespace

std::vector<std::string> WriteSweepOutputs(const std::string& dir, const SweepSpec& spec,
                                           const std::vector<SweepRun>& runs) {
  std::vector<std::string> files;
  WriteRunFiles(dir, spec, runs, &files);
  if (spec.montecarlo.enabled) {
    const std::vector<MonteCarloCell> cells = SummarizeMonteCarlo(spec, runs);
    const std::string csv = (fs::path(dir) / "montecarlo.csv").string();
    const std::string ctext = MonteCarloCsv(spec, cells);
    WriteFileAtomic(csv, ctext);
    const std::string md = (fs::path(dir) / "montecarlo.md").string();
    const std::string mtext = MonteCarloMarkdown(spec, cells);
    WriteFileAtomic(md, mtext);
    files.push_back(csv);
    files.push_back(md);
  }

  // Overlay figures: one set per combination of the non-overlay axes.
  const int overlay = OverlayAxis(spec);
  if (spec.figures && !runs.empty()) {
    std::map<std::string, std::vector<const SweepRun*>> groups;
    std::vector<std::string> order;
    for (const SweepRun& r : runs) {
      const std::string g = GroupName(spec, r, overlay, "_", "-");
      if (!groups.count(g)) order.push_back(g);
      groups[g].push_back(&r);
    }
    const std::string what = overlay >= 0 ? spec.axes[overlay].name : std::string("run");
    const std::string base = fs::path(spec.base_file).stem().string();
    // the first max_groups groups, exactly those whose runs kept a trace (DrawnRuns); a group
    // without a drawable curve (every flight failed before its second row) draws nothing
    if (static_cast<int>(order.size()) > spec.max_figure_groups) {
      order.resize(static_cast<std::size_t>(spec.max_figure_groups));
    }
    for (const std::string& g : order) {
      std::vector<OverlayCurve> curves;
      for (const SweepRun* r : groups[g]) {
        if (r->flight.trace.rows() < 2) continue;
        std::string title = overlay >= 0 ? what + " = " + r->values[overlay] : r->label;
        if (what == "mass") title += " kg";
        if (!r->flight.ok()) title += " (" + std::string(ToString(r->flight.status)) + ")";
        curves.push_back({title, &r->flight.trace});
      }
      if (curves.empty()) continue;
      const std::string stem = "by_" + what + (g.empty() ? "" : "_" + Sanitize(g));
      const std::string sub = g.empty() ? "" : " (" + GroupName(spec, *groups[g][0], overlay, ", ", " = ") + ")";
      const std::string title = base + ": " + what + " overlay" + sub + ", " + ToString(spec.plant);
      const std::string pos = (fs::path(dir) / (stem + "_position.png")).string();
      WriteOverlayFigure(pos, "Position, " + title, curves, PositionPanels());
      const std::string att = (fs::path(dir) / (stem + "_attitude.png")).string();
      WriteOverlayFigure(att, "Attitude, " + title, curves, AttitudePanels());
      const std::string p3 = (fs::path(dir) / (stem + "_path3d.png")).string();
      WritePath3dFigure(p3, "3D path, " + title, curves);
      files.insert(files.end(), {pos, att, p3});
    }
  }
  return files;
}

const std::vector<std::string>& MonteCarloMetrics() {
  static const std::vector<std::string> kMetrics = {
      "iae_x", "iae_y", "iae_z", "iae_phi", "iae_theta", "iae_psi", "iae_total",
      "chattering_T", "chattering_tau_phi", "chattering_tau_theta", "chattering_tau_psi",
      "peak_rotor_speed", "time_saturated", "final_error"};
  return kMetrics;
}

std::vector<double> MonteCarloMetricValues(const Flight& f) {
  std::vector<double> v;
  for (int c = 0; c < kNumChannels; ++c) v.push_back(f.iae[c]);
  v.push_back(f.iae_total());
  for (int k = 0; k < 4; ++k) v.push_back(f.chattering[k]);
  v.push_back(f.peak_rotor_speed);
  v.push_back(f.time_saturated);
  v.push_back(f.final_error);
  return v;
}

std::vector<MonteCarloCell> SummarizeMonteCarlo(const SweepSpec& spec,
                                                const std::vector<SweepRun>& runs) {
  std::vector<MonteCarloCell> cells;
  const std::size_t nm = MonteCarloMetrics().size();
  std::vector<std::vector<std::vector<double>>> values;  // cell, metric, ok flights
  for (const SweepRun& r : runs) {
    if (r.cell < 0) continue;
    if (r.cell >= static_cast<int>(cells.size())) {
      MonteCarloCell c;
      c.cell = r.cell;
      c.values = r.values;
      for (std::size_t a = 0; a < spec.axes.size(); ++a) {
        if (spec.axes[a].swept) {
          c.label += (c.label.empty() ? "" : " ") + spec.axes[a].name + "=" + r.values[a];
        }
      }
      if (c.label.empty()) c.label = "base";
      cells.push_back(c);
      values.emplace_back(nm);
    }
    MonteCarloCell& c = cells[r.cell];
    ++c.flights;
    if (!r.flight.ok()) continue;
    ++c.ok;
    const std::vector<double> v = MonteCarloMetricValues(r.flight);
    for (std::size_t m = 0; m < nm; ++m) {
      if (std::isfinite(v[m])) values[r.cell][m].push_back(v[m]);
    }
  }
  for (std::size_t ci = 0; ci < cells.size(); ++ci) {
    for (std::size_t m = 0; m < nm; ++m) {
      std::vector<double>& x = values[ci][m];
      MonteCarloStat st;
      if (!x.empty()) {
        std::sort(x.begin(), x.end());
        double sum = 0.0;  // in sorted order: the same bits whatever the flights' order
        for (double v : x) sum += v;
        st.mean = sum / static_cast<double>(x.size());
        st.median = Percentile(x, 0.5);
        st.p5 = Percentile(x, 0.05);
        st.p95 = Percentile(x, 0.95);
      }
      cells[ci].stats.push_back(st);
    }
  }
  return cells;
}

std::string MonteCarloCsv(const SweepSpec& spec, const std::vector<MonteCarloCell>& cells) {
  std::ostringstream os;
  os << "cell,label";
  for (const SweepAxis& ax : spec.axes) os << "," << CsvField(ax.name);
  os << ",flights,ok,ok_fraction";
  for (const std::string& m : MonteCarloMetrics()) {
    os << "," << m << "_mean," << m << "_median," << m << "_p5," << m << "_p95";
  }
  os << "\n";
  for (const MonteCarloCell& c : cells) {
    os << c.cell << "," << CsvField(c.label);
    for (const std::string& v : c.values) os << "," << CsvField(v);
    os << "," << c.flights << "," << c.ok << ","
       << G10(static_cast<double>(c.ok) / static_cast<double>(std::max(1LL, c.flights)));
    for (const MonteCarloStat& st : c.stats) {
      os << "," << G10(st.mean) << "," << G10(st.median) << "," << G10(st.p5) << ","
         << G10(st.p95);
    }
    os << "\n";
  }
  return os.str();
}

namespace {

std::string DistributionText(const Distribution& d) {
  const char* name = d.kind == Distribution::Kind::kUniform   ? "uniform"
                     : d.kind == Distribution::Kind::kNormal  ? "normal"
                     : d.kind == Distribution::Kind::kInteger ? "integer"
                                                              : "lognormal";
  std::string t = std::string(name) + " [" + G10(d.p0) + ", " + G10(d.p1) + "]";
  if (d.size > 1) t += " x" + std::to_string(d.size);
  return t;
}

std::string Cellv(double v, int digits) {
  return std::isnan(v) ? std::string("-") : FormatFixed(v, digits);
}

}  // namespace

std::string MonteCarloMarkdown(const SweepSpec& spec, const std::vector<MonteCarloCell>& cells) {
  const MonteCarloSpec& mc = spec.montecarlo;
  std::ostringstream md;
  md << "# Monte-Carlo: " << fs::path(spec.base_file).stem().string() << ", "
     << ToString(spec.plant) << " plant\n\n"
     << mc.samples << " samples per grid cell, seed " << mc.seed
     << " (the same draws in every cell). Drawn:\n\n";
  for (const DrawSpec& ds : mc.draws) md << "- `" << ds.key << "`: " << DistributionText(ds.dist) << "\n";
  md << "\nStatistics over the flights that ended `ok`; percentiles by linear interpolation "
        "between closest ranks (rank (n - 1) p, Hyndman & Fan definition 7, NumPy's "
        "default).\n\n"
     << "| cell | flights | ok | IAE total mean | median | p5 | p95 | chattering tau_phi "
        "mean [N m/s] | p95 | final error median [m] | p95 |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|\n";
  const auto& names = MonteCarloMetrics();
  auto at = [&](const MonteCarloCell& c, const std::string& m) -> const MonteCarloStat& {
    return c.stats[std::find(names.begin(), names.end(), m) - names.begin()];
  };
  for (const MonteCarloCell& c : cells) {
    const MonteCarloStat& iae = at(c, "iae_total");
    const MonteCarloStat& ch = at(c, "chattering_tau_phi");
    const MonteCarloStat& fe = at(c, "final_error");
    md << "| " << c.label << " | " << c.flights << " | "
       << FormatFixed(100.0 * static_cast<double>(c.ok) / static_cast<double>(std::max(1LL, c.flights)), 1)
       << " % | " << Cellv(iae.mean, 4) << " | " << Cellv(iae.median, 4) << " | "
       << Cellv(iae.p5, 4) << " | " << Cellv(iae.p95, 4) << " | " << Cellv(ch.mean, 3) << " | "
       << Cellv(ch.p95, 3) << " | " << Cellv(fe.median, 4) << " | " << Cellv(fe.p95, 4) << " |\n";
  }
  md << "\nEvery metric per cell: `montecarlo.csv`; every flight with its drawn values: "
        "`runs.csv`.\n";
  return md.str();
}

std::vector<std::string> WriteEnvelopeOutputs(const std::string& dir, const SweepSpec& spec,
                                              const std::vector<EnvelopeRow>& rows) {
  std::vector<std::string> files;
  std::vector<SweepRun> probes;
  for (const auto& row : rows) probes.insert(probes.end(), row.probes.begin(), row.probes.end());
  WriteRunFiles(dir, spec, probes, &files);
  const EnvelopeSpec& e = spec.envelope;

  std::ostringstream csv, md;
  // Key axes add columns after seed (row.values[4...]).
  std::string key_head, key_md_head, key_md_rule;
  for (const SweepAxis& ax : spec.axes) {
    if (!ax.key_axis) continue;
    key_head += "," + CsvField(ax.name);
    key_md_head += " " + ax.name + " |";
    key_md_rule += "---|";
  }
  csv << "wind,controller,actuation,seed" << key_head
      << ",limit_kg,first_fail_kg,probes,thesis_kg\n";
  md << "# Load envelope: " << fs::path(spec.base_file).stem().string() << ", "
     << ToString(spec.plant) << " plant\n\n"
     << "Largest mass (bisection on a " << G10(e.resolution) << " kg grid in [" << G10(e.min)
     << ", " << G10(e.max) << "] kg) whose flight ends `ok` with max |p - p_des| <= "
     << G10(e.final_error) << " m over the last " << G10(100 * spec.final_window)
     << " % of the run. Thesis: BSMC 18 kg (12 kg under the largest wind), SMC 10 kg, "
        "BSC 13 kg (§5.4, §6.1).\n\n"
     << "| wind | controller | actuation | seed |" << key_md_head
     << " limit [kg] | first failing [kg] | thesis [kg] | failure above the limit |\n"
        "|---|---|---|---|" << key_md_rule << "---|---|---|---|\n";
  for (const auto& row : rows) {
    // row.values: wind, controller, actuation, seed (the non-mass axes, in order)
    const std::string& wind = row.values[0];
    const std::string& ctrl = row.values[1];
    const std::string limit = std::isnan(row.limit.limit) ? "none" : G10(row.limit.limit);
    const std::string fail =
        std::isnan(row.limit.first_fail) ? "> " + G10(e.max) : G10(row.limit.first_fail);
    const std::string law = row.probes.empty() ? ctrl : row.probes[0].scenario.controller;
    const std::string thesis = ThesisLoadClaim(law, wind);
    std::string key_csv, key_md;
    for (std::size_t a = 4; a < row.values.size(); ++a) {
      key_csv += "," + CsvField(row.values[a]);
      key_md += " " + row.values[a] + " |";
    }
    csv << CsvField(wind) << "," << CsvField(ctrl) << "," << row.values[2] << "," << row.values[3]
        << key_csv << "," << (std::isnan(row.limit.limit) ? "" : G10(row.limit.limit)) << ","
        << (std::isnan(row.limit.first_fail) ? "" : G10(row.limit.first_fail)) << ","
        << row.probes.size() << "," << thesis << "\n";
    std::string why;
    for (const auto& p : row.probes) {
      if (!std::isnan(row.limit.first_fail) && std::abs(p.mass - row.limit.first_fail) < 1e-9) {
        const Flight& f = p.flight;
        why = f.ok() ? "final error " + FormatFixed(f.final_error, 3) + " m"
                     : std::string(ToString(f.status)) + " at " + FormatFixed(f.status_time, 2) + " s (" +
                           f.status_reason + ")";
      }
    }
    md << "| " << wind << " | " << ctrl << " | " << row.values[2] << " | " << row.values[3]
       << " |" << key_md << " " << limit << " | " << fail << " | " << (thesis.empty() ? "-" : thesis) << " | "
       << why << " |\n";
  }
  const std::string cpath = (fs::path(dir) / "envelope.csv").string();
  const std::string ctext = csv.str();
  WriteFileAtomic(cpath, ctext);
  files.push_back(cpath);
  const std::string mpath = (fs::path(dir) / "envelope.md").string();
  const std::string mtext = md.str();
  WriteFileAtomic(mpath, mtext);
  files.push_back(mpath);
  return files;
}

}  // namespace quadsim
