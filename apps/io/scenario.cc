#include "apps/io/scenario.h"

#include <limits>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "apps/io/input_error.h"
#include "controller/trajectory/trajectories.h"

#ifndef QUADSIM_SOURCE_DIR
#define QUADSIM_SOURCE_DIR "."
#endif

namespace quadsim {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

// Where a key came from, for messages: "FILE:LINE" or "FILE: --set k=v".
class Context {
 public:
  Context(std::string file, std::map<std::string, std::string> overrides)
      : file_(std::move(file)), overrides_(std::move(overrides)) {}

  [[noreturn]] void Fail(const YAML::Node& node, const YAML::Node& parent,
                         const std::string& key, const std::string& what) const {
    ThrowInputError(file_, overrides_, key, node, parent, what);
  }

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  std::map<std::string, std::string> overrides_;  // dotted key -> "key=value" as typed
};

// Reads the keys of one YAML map, checking types and ranges; Finish() refuses unknown keys.
class MapReader {
 public:
  MapReader(const Context& ctx, YAML::Node node, std::string prefix, const YAML::Node& parent)
      : ctx_(ctx), node_(std::move(node)), prefix_(std::move(prefix)) {
    if (!node_.IsMap()) {
      ctx_.Fail(node_, parent, prefix_.empty() ? "(top level)" : prefix_, "expected a map of keys");
    }
  }

  std::string Key(const std::string& k) const { return prefix_.empty() ? k : prefix_ + "." + k; }

  // The child node, or an undefined node when absent. Marks the key as known.
  YAML::Node Get(const std::string& k) {
    known_.insert(k);
    YAML::Node child = node_[k];
    if (child.IsDefined() && child.IsNull()) return YAML::Node(YAML::NodeType::Undefined);
    return child;
  }
  bool Has(const std::string& k) {
    known_.insert(k);
    YAML::Node child = node_[k];
    return child.IsDefined() && !child.IsNull();
  }

  [[noreturn]] void Fail(const std::string& k, const YAML::Node& n, const std::string& what) const {
    ctx_.Fail(n, node_, Key(k), what);
  }

  double Number(const std::string& k, double def, double lo, double hi, bool lo_open = false) {
    YAML::Node n = Get(k);
    if (!n.IsDefined()) return def;
    const double v = ToNumber(k, n);
    CheckRange(k, n, v, lo, hi, lo_open);
    return v;
  }
  std::optional<double> OptionalNumber(const std::string& k, double lo, double hi,
                                       bool lo_open = false) {
    YAML::Node n = Get(k);
    if (!n.IsDefined()) return std::nullopt;
    const double v = ToNumber(k, n);
    CheckRange(k, n, v, lo, hi, lo_open);
    return v;
  }
  long long Integer(const std::string& k, long long def, long long lo, long long hi) {
    YAML::Node n = Get(k);
    if (!n.IsDefined()) return def;
    long long v = 0;
    if (!n.IsScalar() || !YAML::convert<long long>::decode(n, v)) {
      Fail(k, n, "expected an integer, got " + Describe(n));
    }
    if (v < lo || v > hi) {
      Fail(k, n, "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
                     std::to_string(v));
    }
    return v;
  }
  bool Bool(const std::string& k, bool def) {
    YAML::Node n = Get(k);
    if (!n.IsDefined()) return def;
    bool v = false;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) {
      Fail(k, n, "expected true or false, got " + Describe(n));
    }
    return v;
  }
  std::string String(const std::string& k, const std::string& def) {
    YAML::Node n = Get(k);
    if (!n.IsDefined()) return def;
    if (!n.IsScalar()) Fail(k, n, "expected a string, got " + Describe(n));
    return n.Scalar();
  }
  std::string Choice(const std::string& k, const std::string& def,
                     const std::vector<std::string>& choices) {
    YAML::Node n = Get(k);
    const std::string v = String(k, def);
    for (const auto& c : choices) {
      if (v == c) return v;
    }
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    Fail(k, n, "'" + v + "' is not one of: " + list);
  }
  Eigen::VectorXd Vector(const std::string& k, const Eigen::VectorXd& def) {
    YAML::Node n = Get(k);
    if (!n.IsDefined()) return def;
    return ToVector(k, n, def.size());
  }
  Eigen::Vector3d Vec3(const std::string& k, const Eigen::Vector3d& def) {
    return Vector(k, def);
  }

  double ToNumber(const std::string& k, const YAML::Node& n) const {
    double v = 0;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, v)) {
      Fail(k, n, "expected a number, got " + Describe(n));
    }
    if (!std::isfinite(v)) Fail(k, n, "must be finite");
    return v;
  }
  Eigen::VectorXd ToVector(const std::string& k, const YAML::Node& n, int size) const {
    if (!n.IsSequence() || static_cast<int>(n.size()) != size) {
      Fail(k, n, "expected a list of " + std::to_string(size) + " numbers, got " + Describe(n));
    }
    Eigen::VectorXd v(size);
    for (int i = 0; i < size; ++i) {
      double x = 0;
      if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], x) || !std::isfinite(x)) {
        Fail(k, n, "element " + std::to_string(i) + " is not a finite number");
      }
      v[i] = x;
    }
    return v;
  }
  void CheckRange(const std::string& k, const YAML::Node& n, double v, double lo, double hi,
                  bool lo_open) const {
    if ((lo_open ? v <= lo : v < lo) || v > hi) {
      std::ostringstream os;
      os << "must be in " << (lo_open ? "(" : "[") << lo << ", " << hi << "], got " << v;
      Fail(k, n, os.str());
    }
  }

  // Refuses any key of the map that no Get() asked for.
  void Finish() const {
    for (auto it = node_.begin(); it != node_.end(); ++it) {
      const std::string k = it->first.Scalar();
      if (known_.count(k) == 0) {
        std::string list;
        for (const auto& c : known_) list += (list.empty() ? "" : ", ") + c;
        ctx_.Fail(it->first, node_, Key(k), "unknown key (known here: " + list + ")");
      }
    }
  }

  static std::string Describe(const YAML::Node& n) {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list of " + std::to_string(n.size());
    if (n.IsMap()) return "a map";
    return "nothing";
  }

  const YAML::Node& node() const { return node_; }
  const Context& ctx() const { return ctx_; }

 private:
  const Context& ctx_;
  YAML::Node node_;
  std::string prefix_;
  std::set<std::string> known_;
};

std::string ResolvePath(const std::string& dir, const std::string& p) {
  if (p.empty()) return p;
  fs::path path(p);
  if (path.is_absolute()) return p;
  return (fs::path(dir) / path).lexically_normal().string();
}

// A path key that must name an existing regular file.
std::string ExistingFile(MapReader& r, const std::string& k, const std::string& dir,
                         const std::string& def) {
  YAML::Node n = r.Get(k);
  if (!n.IsDefined()) return def;
  const std::string raw = r.String(k, "");
  if (raw.empty()) r.Fail(k, n, "empty path");
  const std::string p = ResolvePath(dir, raw);
  std::error_code ec;
  if (!fs::is_regular_file(p, ec)) r.Fail(k, n, "file not found: " + p);
  return p;
}

// A scalar as text (numbers keep the spelling the user wrote).
std::string ScalarText(MapReader& r, const std::string& k, const YAML::Node& n) {
  if (!n.IsScalar()) r.Fail(k, n, "expected a single value, got " + MapReader::Describe(n));
  return n.Scalar();
}

// trajectory: {type: ..., <MakeTrajectory parameters>}. Waypoint `points` may be a list of
// [t, x, y, z] or the factory's "t x y z; ..." text.
void ReadTrajectory(MapReader& parent, Scenario* s) {
  YAML::Node n = parent.Get("trajectory");
  if (!n.IsDefined()) return;
  if (n.IsScalar()) {  // shorthand: trajectory: circle
    s->trajectory = parent.Choice("trajectory", "setpoint", TrajectoryTypes());
    return;
  }
  MapReader r(parent.ctx(), n, "trajectory", parent.node());
  s->trajectory = r.Choice("type", "setpoint", TrajectoryTypes());
  std::map<std::string, YAML::Node> nodes;
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (k == "type") continue;
    YAML::Node v = r.Get(k);
    if (!v.IsDefined()) continue;
    nodes[k] = v;
    if (k == "points" && v.IsSequence()) {
      std::ostringstream os;
      os.precision(17);
      for (std::size_t i = 0; i < v.size(); ++i) {
        const Eigen::VectorXd p = r.ToVector("points", v[i], 4);
        os << (i ? "; " : "") << p[0] << " " << p[1] << " " << p[2] << " " << p[3];
      }
      s->trajectory_params[k] = os.str();
    } else {
      s->trajectory_params[k] = ScalarText(r, k, v);
    }
  }
  std::string error;
  if (!MakeTrajectory(s->trajectory, s->trajectory_params, &error)) {
    // Point at the parameter the factory names, if any.
    for (const auto& [k, v] : nodes) {
      if (error.find("'" + k + "'") != std::string::npos) r.Fail(k, v, error);
    }
    r.Fail("type", n["type"].IsDefined() ? n["type"] : n, error);
  }
  r.Finish();
}

// switching: per channel (x, y, z, phi, theta, psi) or group (position = x, y, z;
// attitude = phi, theta, psi): a function name or {function, boundary}. Returns gains params.
std::vector<std::pair<std::string, std::string>> ReadSwitching(MapReader& parent) {
  std::vector<std::pair<std::string, std::string>> params;
  YAML::Node n = parent.Get("switching");
  if (!n.IsDefined()) return params;
  MapReader r(parent.ctx(), n, "switching", parent.node());
  const std::vector<std::pair<std::string, std::vector<std::string>>> groups = {
      {"position", {"x", "y", "z"}}, {"attitude", {"phi", "theta", "psi"}},
      {"x", {"x"}}, {"y", {"y"}}, {"z", {"z"}},
      {"phi", {"phi"}}, {"theta", {"theta"}}, {"psi", {"psi"}}};
  for (const auto& [key, channels] : groups) {
    YAML::Node v = r.Get(key);
    if (!v.IsDefined()) continue;
    std::string function;
    std::optional<double> boundary;
    if (v.IsScalar()) {
      function = r.Choice(key, "", {"sign", "sat", "tanh"});
    } else {
      MapReader m(parent.ctx(), v, r.Key(key), n);
      function = m.Choice("function", "sat", {"sign", "sat", "tanh"});
      boundary = m.OptionalNumber("boundary", 0.0, 1e6, /*lo_open=*/true);
      m.Finish();
    }
    for (const auto& ch : channels) {
      params.emplace_back("switch_" + ch, function);
      if (boundary) {
        std::ostringstream os;
        os.precision(17);
        os << *boundary;
        params.emplace_back("boundary_" + ch, os.str());
      }
    }
  }
  r.Finish();
  return params;
}

WindConfig ReadWind(MapReader& parent, const std::string& dir, unsigned long long seed) {
  WindConfig w;
  w.seed = seed;
  YAML::Node n = parent.Get("wind");
  if (!n.IsDefined()) return w;
  MapReader r(parent.ctx(), n, "wind", parent.node());
  w.type = r.Choice("type", "none", {"none", "constant", "gust", "steps", "dryden", "csv"});
  w.amplitude = r.Vec3("amplitude", w.amplitude);
  w.omega = r.Number("omega", w.omega, 0.0, 1e4);
  w.phase = r.Vec3("phase", w.phase);
  YAML::Node steps = r.Get("steps");
  if (steps.IsDefined()) {
    if (!steps.IsSequence()) r.Fail("steps", steps, "expected a list of {t: s, value: [dx,dy,dz]}");
    for (std::size_t i = 0; i < steps.size(); ++i) {
      MapReader s(parent.ctx(), steps[i], "wind.steps[" + std::to_string(i) + "]", steps);
      const double t = s.Number("t", 0.0, 0.0, 1e9);
      if (!w.step_times.empty() && t <= w.step_times.back()) {
        s.Fail("t", steps[i], "step times must increase");
      }
      w.step_times.push_back(t);
      w.step_values.push_back(s.Vec3("value", Eigen::Vector3d::Zero()));
      s.Finish();
    }
  }
  w.sigma = r.Vec3("sigma", w.sigma);
  for (int i = 0; i < 3; ++i) {
    if (w.sigma[i] < 0) r.Fail("sigma", n["sigma"], "must be >= 0");
  }
  w.tau = r.Number("tau", w.tau, 0.0, 1e6, true);
  w.sample_dt = r.Number("sample_dt", w.sample_dt, 0.0, 10.0, true);
  w.seed = static_cast<unsigned long long>(
      r.Integer("seed", static_cast<long long>(seed), 0, std::numeric_limits<long long>::max()));
  w.csv_path = ExistingFile(r, "csv", dir, "");
  if (w.type == "steps" && w.step_times.empty()) r.Fail("steps", n, "required for type steps");
  if (w.type == "csv" && w.csv_path.empty()) r.Fail("csv", n, "required for type csv");
  r.Finish();
  std::string error;
  if (!w.Make(&error)) r.Fail("type", n["type"].IsDefined() ? n["type"] : n, error);
  return w;
}

// Applies "a.b.c=value" to the tree, creating maps as needed.
void SetPath(YAML::Node node, const std::vector<std::string>& parts, std::size_t i,
             const YAML::Node& value) {
  if (i + 1 == parts.size()) {
    node[parts[i]] = value;
    return;
  }
  YAML::Node child = node[parts[i]];
  if (!child.IsDefined() || !child.IsMap()) {
    node[parts[i]] = YAML::Node(YAML::NodeType::Map);
  }
  SetPath(node[parts[i]], parts, i + 1, value);
}

}  // namespace

std::string DefaultModelPath() { return std::string(QUADSIM_SOURCE_DIR) + "/models/quadrotor.xml"; }
std::string DefaultGainsPath() { return std::string(QUADSIM_SOURCE_DIR) + "/apps/gains/thesis.yaml"; }
std::string ScenarioDir() { return std::string(QUADSIM_SOURCE_DIR) + "/apps/scenarios"; }

Scenario ParseScenario(const std::string& yaml_text, const std::string& file,
                       const std::string& dir, const std::vector<std::string>& overrides) {
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    throw ScenarioError(file + ":" + std::to_string(e.mark.line + 1) + ": key '(syntax)': " +
                        e.msg);
  }
  if (!root.IsDefined() || root.IsNull()) root = YAML::Node(YAML::NodeType::Map);
  if (!root.IsMap()) {
    throw ScenarioError(file + ":1: key '(top level)': expected a map of keys");
  }

  // Overrides: "key=value", value parsed as YAML.
  std::map<std::string, std::string> set_map;
  for (const std::string& o : overrides) {
    const auto eq = o.find('=');
    if (eq == std::string::npos || eq == 0) {
      throw ScenarioError(file + ": --set " + o + ": key '" + o +
                          "': expected key=value (e.g. video.fps=30)");
    }
    const std::string key = o.substr(0, eq);
    const std::string text = o.substr(eq + 1);
    std::vector<std::string> parts;
    std::stringstream ss(key);
    std::string part;
    while (std::getline(ss, part, '.')) {
      if (part.empty()) {
        throw ScenarioError(file + ": --set " + o + ": key '" + key + "': empty path element");
      }
      parts.push_back(part);
    }
    YAML::Node value;
    try {
      value = YAML::Load(text);
    } catch (const YAML::Exception& e) {
      throw ScenarioError(file + ": --set " + o + ": key '" + key + "': " + e.msg);
    }
    SetPath(root, parts, 0, value);
    set_map[key] = o;
  }

  Context ctx(file, set_map);
  MapReader r(ctx, root, "", root);
  Scenario s;
  s.file = file;
  s.dir = dir;
  s.name = r.String("name", fs::path(file).stem().string());
  if (s.name.empty() || s.name.find('/') != std::string::npos) {
    r.Fail("name", root["name"], "must be a non-empty name without '/'");
  }
  s.description = r.String("description", "");
  s.model = ExistingFile(r, "model", dir, DefaultModelPath());
  s.mass = r.OptionalNumber("mass", 0.0, 1000.0, /*lo_open=*/true);
  s.controller_mass = r.OptionalNumber("controller_mass", 0.0, 1000.0, true);
  {
    YAML::Node n = r.Get("controller");
    s.controller = r.Choice("controller", "bsmc", {"bsmc", "smc", "bsc"});
    ControlLaw law = ControlLaw::kBsmc;
    if (!ParseControlLaw(s.controller, &law)) r.Fail("controller", n, "unknown controller");
    s.gains = Gains::Default(law);
    YAML::Node gn = r.Get("gains");
    s.gains_file = ExistingFile(r, "gains", dir, "");
    if (!s.gains_file.empty()) {
      std::string error;
      if (!LoadGainsFile(s.gains_file, law, &s.gains, &error)) r.Fail("gains", gn, error);
      if (s.gains.law() != law) {
        r.Fail("gains", gn, std::string("the gains file is for controller '") +
                                ToString(s.gains.law()) + "', the scenario says '" +
                                s.controller + "'");
      }
    }
    // Switching functions, then inline overrides, on top of the file.
    for (const auto& [k, v] : ReadSwitching(r)) {
      const std::string error = s.gains.Apply({{k, v}});
      if (!error.empty()) r.Fail("switching", root["switching"], error);
    }
    YAML::Node go = r.Get("gains_override");
    if (go.IsDefined()) {
      MapReader g(ctx, go, "gains_override", root);
      for (auto it = go.begin(); it != go.end(); ++it) {
        const std::string k = it->first.Scalar();
        YAML::Node v = g.Get(k);
        if (!v.IsDefined()) continue;
        const std::string error = s.gains.Apply({{k, ScalarText(g, k, v)}});
        if (!error.empty()) g.Fail(k, v, error);
      }
      g.Finish();
    }
    const std::string error = s.gains.Validate();
    if (!error.empty()) r.Fail(go.IsDefined() ? "gains_override" : "gains", go, error);
  }
  ReadTrajectory(r, &s);
  s.seed = static_cast<unsigned long long>(
      r.Integer("seed", 1, 0, std::numeric_limits<long long>::max()));
  s.wind = ReadWind(r, dir, s.seed);
  {
    YAML::Node n = r.Get("actuation");
    const std::string a = r.Choice("actuation", "ideal", {"ideal", "bldc"});
    if (!ParseActuationMode(a, &s.actuation)) r.Fail("actuation", n, "unknown mode");
  }
  s.duration = r.Number("duration", 20.0, 0.0, 36000.0, true);
  s.dt = r.Number("dt", 1e-3, 1e-6, 0.05);
  if (s.duration / s.dt > 1e8) r.Fail("duration", root["duration"], "more than 1e8 steps");
  s.wind.duration = std::max(s.wind.duration, s.duration + 1.0);  // Dryden table covers the run
  s.integrator = r.Choice("integrator", "rk4", {"rk4", "euler"});
  YAML::Node init = r.Get("initial");
  if (init.IsDefined()) {
    MapReader i(ctx, init, "initial", root);
    s.initial.position = i.Vec3("position", s.initial.position);
    s.initial.euler = i.Vec3("euler", s.initial.euler);
    if (std::abs(s.initial.euler.y()) >= kPi / 2) {
      i.Fail("euler", init["euler"], "|theta| must be below pi/2");
    }
    if (i.Has("rotor_speeds")) {
      Eigen::Vector4d w = i.Vector("rotor_speeds", Eigen::Vector4d::Zero());
      if ((w.array() < 0).any()) i.Fail("rotor_speeds", init["rotor_speeds"], "must be >= 0");
      s.initial.rotor_speeds = w;
    }
    i.Finish();
  }
  YAML::Node video = r.Get("video");
  if (video.IsDefined()) {
    MapReader v(ctx, video, "video", root);
    s.video.enabled = v.Bool("enabled", s.video.enabled);
    s.video.width = static_cast<int>(v.Integer("width", s.video.width, 16, 3840));
    s.video.height = static_cast<int>(v.Integer("height", s.video.height, 16, 2160));
    if (s.video.width % 2 != 0) v.Fail("width", video["width"], "must be even (yuv420p)");
    if (s.video.height % 2 != 0) v.Fail("height", video["height"], "must be even (yuv420p)");
    s.video.fps = static_cast<int>(v.Integer("fps", s.video.fps, 1, 240));
    s.video.camera = v.Choice("camera", s.video.camera, {"chase", "fixed", "top"});
    s.video.crf = static_cast<int>(v.Integer("crf", s.video.crf, 0, 51));
    v.Finish();
  }
  YAML::Node logn = r.Get("log");
  if (logn.IsDefined()) {
    MapReader l(ctx, logn, "log", root);
    s.log_rate = l.Number("rate", s.log_rate, 0.0, 1e6, /*lo_open=*/true);
    l.Finish();
  }
  YAML::Node figs = r.Get("figures");
  if (figs.IsDefined()) {
    MapReader f(ctx, figs, "figures", root);
    s.figures = f.Bool("enabled", true);
    f.Finish();
  }
  r.Finish();

  YAML::Emitter out;
  out << root;
  s.resolved_yaml = out.c_str();
  return s;
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  std::ifstream in(path);
  std::error_code ec;
  if (!in || !fs::is_regular_file(path, ec)) {
    throw ScenarioError(path + ":0: key '(file)': cannot read the scenario file");
  }
  std::stringstream buf;
  buf << in.rdbuf();
  const std::string dir = fs::path(path).parent_path().empty()
                              ? std::string(".")
                              : fs::path(path).parent_path().string();
  return ParseScenario(buf.str(), path, dir, overrides);
}

}  // namespace quadsim
