#include "apps/io/scenario.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "apps/io/data_dir.h"
#include "apps/io/input_reader.h"
#include "apps/io/mjcf_files.h"
#include "controller/estimation/raw_sensors.h"
#include "controller/sim/flight.h"
#include "controller/trajectory/trajectories.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

constexpr double kPi = 3.14159265358979323846;

// trajectory: {type: ..., <MakeTrajectory parameters>}. Waypoint `points` may be a list of
// [t, x, y, z] or the factory's "t x y z; ..." text.
void ReadTrajectory(InputReader& parent, Scenario* s) {
  YAML::Node n = parent.Get("trajectory");
  if (!n.IsDefined()) return;
  if (n.IsScalar()) {  // shorthand: trajectory: circle
    s->trajectory = parent.Choice("trajectory", "setpoint", TrajectoryTypes());
    return;
  }
  InputReader r = parent.Sub(n, "trajectory");
  s->trajectory = r.Choice("type", "setpoint", TrajectoryTypes());
  std::map<std::string, YAML::Node> nodes;
  for (const std::string& k : r.Keys()) {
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
      s->trajectory_params[k] = r.ToScalar(k, v);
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
std::vector<std::pair<std::string, std::string>> ReadSwitching(InputReader& parent) {
  std::vector<std::pair<std::string, std::string>> params;
  YAML::Node n = parent.Get("switching");
  if (!n.IsDefined()) return params;
  InputReader r = parent.Sub(n, "switching");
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
      InputReader m = r.Sub(v, key);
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

WindConfig ReadWind(InputReader& parent, unsigned long long seed) {
  WindConfig w;
  w.seed = seed;
  YAML::Node n = parent.Get("wind");
  if (!n.IsDefined()) return w;
  InputReader r = parent.Sub(n, "wind");
  w.type = r.Choice("type", "none",
                    {"none", "constant", "gust", "steps", "gauss_markov", "dryden", "csv"});
  w.amplitude = r.Vec3("amplitude", w.amplitude);
  w.omega = r.Number("omega", w.omega, 0.0, 1e4);
  w.phase = r.Vec3("phase", w.phase);
  YAML::Node steps = r.Get("steps");
  if (steps.IsDefined()) {
    if (!steps.IsSequence()) r.Fail("steps", steps, "expected a list of {t: s, value: [dx,dy,dz]}");
    for (std::size_t i = 0; i < steps.size(); ++i) {
      InputReader s = r.Sub(steps[i], "steps[" + std::to_string(i) + "]");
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
  w.csv_path = r.ExistingFile("csv");
  if (w.type == "steps" && w.step_times.empty()) r.Fail("steps", n, "required for type steps");
  if (w.type == "csv" && w.csv_path.empty()) r.Fail("csv", n, "required for type csv");
  r.Finish();
  return w;
}

AirConfig ReadAir(InputReader& parent, unsigned long long seed, bool* enabled) {
  AirConfig a;
  a.seed = seed;
  YAML::Node n = parent.Get("air");
  *enabled = n.IsDefined();
  if (!n.IsDefined()) return a;
  InputReader r = parent.Sub(n, "air");
  a.type = r.Choice("type", "none", {"none", "constant", "steps", "gust", "dryden", "csv"});
  a.mean = r.Vec3("mean", a.mean);
  YAML::Node steps = r.Get("steps");
  if (steps.IsDefined()) {
    if (!steps.IsSequence()) r.Fail("steps", steps, "expected a list of {t: s, value: [vx,vy,vz]}");
    for (std::size_t i = 0; i < steps.size(); ++i) {
      InputReader s = r.Sub(steps[i], "steps[" + std::to_string(i) + "]");
      const double t = s.Number("t", 0.0, 0.0, 1e9);
      if (!a.step_times.empty() && t <= a.step_times.back()) {
        s.Fail("t", steps[i], "step times must increase");
      }
      a.step_times.push_back(t);
      a.step_values.push_back(s.Vec3("value", Eigen::Vector3d::Zero()));
      s.Finish();
    }
  }
  a.amplitude = r.Vec3("amplitude", a.amplitude);
  a.start = r.Number("start", a.start, 0.0, 1e9);
  a.gust_duration = r.Number("duration", a.gust_duration, 0.0, 1e6, true);
  // Dryden: explicit sigma and length, or the MIL-HDBK-1797 low-altitude forms at `altitude`
  // for a wind of `w20` at 20 ft (each explicit vector wins over the derived one).
  YAML::Node alt = r.Get("altitude");
  if (alt.IsDefined()) {
    const double h = r.Number("altitude", 3.0, 0.0, 1e4, true);
    const double w20 = r.Number("w20", 0.0, 0.0, 100.0);
    DrydenLowAltitude(h, w20, &a.sigma, &a.length);
  }
  a.sigma = r.Vec3("sigma", a.sigma);
  for (int i = 0; i < 3; ++i) {
    if (a.sigma[i] < 0) r.Fail("sigma", n["sigma"], "must be >= 0 (m/s)");
  }
  a.length = r.Vec3("length", a.length);
  a.airspeed = r.Number("airspeed", a.airspeed, 0.0, 1e3);
  a.sample_dt = r.Number("sample_dt", a.sample_dt, 0.0, 10.0, true);
  a.seed = static_cast<unsigned long long>(
      r.Integer("seed", static_cast<long long>(seed), 0, std::numeric_limits<long long>::max()));
  a.csv_path = r.ExistingFile("csv");
  if (a.type == "steps" && a.step_times.empty()) r.Fail("steps", n, "required for type steps");
  if (a.type == "csv" && a.csv_path.empty()) r.Fail("csv", n, "required for type csv");
  if (a.type == "dryden" && !alt.IsDefined() && !n["length"].IsDefined()) {
    r.Fail("length", n, "type dryden needs length scales [L_u, L_v, L_w] (m) or altitude");
  }
  r.Finish();
  return a;
}

// `battery: {cells, capacity, r_internal, soc0, ocv, cutoff | cutoff_soc}` (bldc only; the
// caller checks the actuation). Every problem names its key of the battery map.
BatteryConfig ReadBattery(InputReader& parent, const YAML::Node& n) {
  if (!n.IsMap()) {
    parent.Fail("battery", n, "expected a map {cells, capacity, r_internal, soc0, ocv, cutoff}");
  }
  InputReader r = parent.Sub(n, "battery");
  BatteryConfig b;
  if (!n["cells"].IsDefined()) r.Fail("cells", n, "required (cells in series)");
  if (!n["capacity"].IsDefined()) r.Fail("capacity", n, "required (Ah)");
  b.cells = static_cast<int>(r.Integer("cells", b.cells, 1, 1000));
  b.capacity_ah = r.Number("capacity", b.capacity_ah, 0.0, 1e6, /*lo_open=*/true);
  b.r_internal = r.Number("r_internal", 0.0, 0.0, 1e3);
  b.soc0 = r.Number("soc0", 1.0, 0.0, 1.0, /*lo_open=*/true);
  const YAML::Node ocv = r.Get("ocv");
  if (ocv.IsDefined()) {
    if (ocv.IsScalar()) {
      if (r.ToScalar("ocv", ocv) != "lipo") {
        r.Fail("ocv", ocv, "expected 'lipo' or a list of [soc, volts per cell] pairs");
      }
    } else if (ocv.IsSequence()) {
      if (ocv.size() < 2 || ocv.size() > 10000) {
        r.Fail("ocv", ocv, "needs 2 to 10000 points [soc, volts per cell]");
      }
      b.ocv.clear();
      for (std::size_t i = 0; i < ocv.size(); ++i) {
        const Eigen::VectorXd p = r.ToVector("ocv", ocv[i], 2);
        b.ocv.push_back({p[0], p[1]});
      }
    } else {
      r.Fail("ocv", ocv, "expected 'lipo' or a list of [soc, volts per cell] pairs");
    }
  }
  const bool by_soc = n["cutoff_soc"].IsDefined();
  if (by_soc && n["cutoff"].IsDefined()) {
    r.Fail("cutoff_soc", n["cutoff_soc"], "give either 'cutoff' (V per cell) or 'cutoff_soc'");
  }
  b.cutoff_volts = r.Number("cutoff", b.cutoff_volts, 0.0, 100.0);
  if (by_soc) b.cutoff_soc = r.Number("cutoff_soc", 0.0, 0.0, 1.0, /*lo_open=*/true);
  r.Finish();
  const std::string error = b.Validate();  // "FIELD: problem", FIELD a key of the map
  if (!error.empty()) {
    const std::string key = error.substr(0, error.find(':'));
    std::string what = error.substr(error.find(':') + 1);
    if (!what.empty() && what[0] == ' ') what.erase(0, 1);
    const YAML::Node v = n[key];
    r.Fail(key, v.IsDefined() ? v : n, what);
  }
  return b;
}

// Builds the air field once to check it; a refusal names the key of the `air` map.
void CheckAir(InputReader& parent, const AirConfig& a) {
  std::string error;
  if (a.Make(&error)) return;
  const YAML::Node n = parent.node()["air"];
  std::string key = "type", what = error;
  if (error.rfind("air.", 0) == 0) {
    const auto colon = error.find(": ");
    if (colon != std::string::npos) {
      key = error.substr(4, colon - 4);
      what = error.substr(colon + 2);
    }
  }
  if (!n.IsMap()) parent.Fail("air", n, what);
  const YAML::Node v = n[key];
  InputReader r = parent.Sub(n, "air");
  r.Fail(key, v.IsDefined() ? v : n, what);
}

// Builds the wind model of `w` once to check it (a CSV is read, a turbulence table sized); a
// refusal names the key of the `wind` map the model names ("wind.csv: ..." -> key wind.csv).
void CheckWind(InputReader& parent, const WindConfig& w) {
  std::string error;
  if (w.Make(&error)) return;
  const YAML::Node wind_map = parent.node();
  const YAML::Node n = wind_map["wind"];
  std::string key = "type";
  std::string what = error;
  if (error.rfind("wind.", 0) == 0) {
    const auto colon = error.find(": ");
    if (colon != std::string::npos) {
      key = error.substr(5, colon - 5);
      what = error.substr(colon + 2);
    }
  }
  if (key == "csv_path") key = "csv";
  if (key == "step_times" || key == "step_values") key = "steps";
  if (key == "duration") key = "sample_dt";  // the table length follows the flight duration
  if (!n.IsMap()) parent.Fail("wind", n, what);
  const YAML::Node v = n[key];
  InputReader r = parent.Sub(n, "wind");
  r.Fail(key, v.IsDefined() ? v : n, what);
}

// The cascade laws' gains keys do not apply to a loaded law.
void ReadPluginLaw(InputReader& parent, const YAML::Node& n, Scenario* s) {
  const LawChoice choice = ReadLawChoice(parent, n);
  s->law = choice.law;
  s->law_params = choice.params;
  s->controller = s->law->name();
  s->where["controller.plugin"] = choice.where;
  // A scenario written for a built-in law (the shipped ones set `switching` or `gains`) flown
  // with a library through --set: the refusal says exactly what to add.
  const char* first = nullptr;  // the first of them given: the refusal is at its line
  std::string unset;
  for (const char* key : {"gains", "gains_override", "switching"}) {
    if (!parent.Get(key).IsDefined()) continue;
    if (first == nullptr) first = key;
    unset += std::string(unset.empty() ? "" : " ") + "--set '" + key + "=~'";
  }
  if (first != nullptr) {
    parent.Fail(first, parent.Get(first),
                std::string("applies to the built-in laws (bsmc, smc, bsc), not to the loaded "
                            "law '") + s->controller +
                    "': use controller.params; to fly the library on this scenario, add " + unset +
                    " (quoted: the shell expands an unquoted ~)");
  }
}

}  // namespace

LawChoice ReadLawChoice(InputReader& parent, const YAML::Node& n) {
  LawChoice out;
  InputReader c = parent.Sub(n, "controller");
  const YAML::Node pn = c.Get("plugin");
  if (!pn.IsDefined()) c.Fail("plugin", n, "required: the path of the law's shared library");
  const std::string path = c.ExistingFile("plugin");
  out.where = c.Where("plugin", pn);
  std::string error;
  out.law = LawLibrary::Load(fs::absolute(path).lexically_normal().string(), &error);
  if (!out.law) c.Fail("plugin", pn, error);
  const std::string& name = out.law->name();
  if (name == "bsmc" || name == "smc" || name == "bsc") {
    c.Fail("plugin", pn, "control law library '" + out.law->path() +
                             "': quadsim_law_name() '" + name + "' is a built-in law's name");
  }
  const YAML::Node params = c.Get("params");
  if (params.IsDefined()) {
    if (!params.IsMap()) c.Fail("params", params, "expected a map of name: number");
    InputReader p = c.Sub(params, "params");
    for (const std::string& k : p.Keys()) {
      const YAML::Node v = p.Get(k);
      if (!v.IsDefined()) continue;
      const double value = p.ToNumber(k, v);
      std::vector<double> values;
      if (!out.law->Resolve({{k, value}}, &values, &error)) p.Fail(k, v, error);
      out.params[k] = value;
    }
    p.Finish();
  }
  c.Finish();
  return out;
}

std::string YamlQuoted(const std::string& text) {
  std::string out = "'";
  for (char ch : text) out += ch == '\'' ? std::string("''") : std::string(1, ch);
  return out + "'";
}

std::string LawChoiceYaml(const LawLibrary& law, const std::map<std::string, double>& params) {
  std::ostringstream os;
  os.precision(17);
  os << "{plugin: " << YamlQuoted(law.path()) << ", params: {";
  bool first = true;
  for (const auto& [k, v] : params) {
    os << (first ? "" : ", ") << k << ": " << v;
    first = false;
  }
  os << "}}";
  return os.str();
}

// Looked up at run time in the data folder (apps/io/data_dir.h): nothing is compiled in.
std::string DefaultModelPath() { return DataDir() + "/models/quadrotor.xml"; }
std::string DefaultGainsPath() { return DataDir() + "/apps/gains/thesis.yaml"; }
std::string ScenarioDir() { return DataDir() + "/apps/scenarios"; }

namespace {

// `mismatch: {mass, inertia, k_t, k_d, motor: {a0, a1, a2, d}}`: factors on the true vehicle
// (controller/vehicle/mismatch.h), each a number in (0, 100]; inertia one number or one per axis.
PlantMismatch ReadMismatch(InputReader& r) {
  PlantMismatch mm;
  YAML::Node n = r.Get("mismatch");
  if (!n.IsDefined()) return mm;
  if (!n.IsMap()) r.Fail("mismatch", n, "expected a map of factors, got " + InputReader::Describe(n));
  InputReader m = r.Sub(n, "mismatch");
  constexpr double kMax = 100.0;
  mm.mass = m.Number("mass", 1.0, 0.0, kMax, /*lo_open=*/true);
  if (YAML::Node in = m.Get("inertia"); in.IsDefined()) {
    if (in.IsScalar()) {
      const double f = m.ToNumber("inertia", in);
      m.CheckRange("inertia", in, f, 0.0, kMax, true);
      mm.inertia = Eigen::Vector3d::Constant(f);
    } else {
      mm.inertia = m.ToVector("inertia", in, 3);
      for (int k = 0; k < 3; ++k) m.CheckRange("inertia", in, mm.inertia[k], 0.0, kMax, true);
    }
  }
  mm.k_t = m.Number("k_t", 1.0, 0.0, kMax, true);
  mm.k_d = m.Number("k_d", 1.0, 0.0, kMax, true);
  if (YAML::Node mo = m.Get("motor"); mo.IsDefined()) {
    if (!mo.IsMap()) m.Fail("motor", mo, "expected a map {a0, a1, a2, d}, got " + InputReader::Describe(mo));
    InputReader f = m.Sub(mo, "motor");
    mm.motor_a0 = f.Number("a0", 1.0, 0.0, kMax, true);
    mm.motor_a1 = f.Number("a1", 1.0, 0.0, kMax, true);
    mm.motor_a2 = f.Number("a2", 1.0, 0.0, kMax, true);
    mm.motor_d = f.Number("d", 1.0, 0.0, kMax, true);
    f.Finish();
  }
  m.Finish();
  return mm;
}

// `control_rate: stage | HZ` and `control_delay: S` (after `dt`): the rules of
// CheckControlTiming (controller/sim/flight.h), each refusal naming its key.
void ReadControlTiming(InputReader& r, Scenario* s) {
  YAML::Node rate = r.Get("control_rate");
  if (rate.IsDefined()) {
    if (rate.IsScalar() && rate.Scalar() == "stage") {
      s->control_rate = 0.0;
    } else {
      double v = 0.0;
      if (!rate.IsScalar() || !YAML::convert<double>::decode(rate, v)) {
        r.Fail("control_rate", rate,
               "expected 'stage' or a rate in Hz, got " + InputReader::Describe(rate));
      }
      s->control_rate = v;
      if (!(v > 0.0) || !std::isfinite(v)) {
        r.Fail("control_rate", rate, "expected 'stage' or a rate in Hz > 0, got " + rate.Scalar());
      }
    }
  }
  YAML::Node delay = r.Get("control_delay");
  s->control_delay = r.Number("control_delay", 0.0, 0.0, 3600.0);
  const std::string e = CheckControlTiming(s->control_rate, s->control_delay, s->dt, nullptr,
                                           nullptr);
  if (e.empty()) return;
  const std::size_t colon = e.find(": ");
  const std::string key = e.substr(0, colon);
  const std::string what = e.substr(colon + 2);
  if (key == "control_delay") r.Fail(key, delay.IsDefined() ? delay : r.node(), what);
  r.Fail("control_rate", rate.IsDefined() ? rate : r.node(), what);
}

// A channel's per-axis value: one number (every axis) or [x, y, z].
Eigen::Vector3d SensorAxes(InputReader& r, const std::string& k, const Eigen::Vector3d& def) {
  const YAML::Node n = r.Get(k);
  if (!n.IsDefined()) return def;
  if (n.IsScalar()) return Eigen::Vector3d::Constant(r.ToNumber(k, n));
  return r.ToVector(k, n, 3);
}

// sensors: perfect | PRESET | {preset: PRESET, seed: N, position|velocity|attitude|rates:
// {rate, latency, noise, bias, random_walk}} (docs/sensors.md). Checked against the plant step dt.
SensorConfig ReadSensors(InputReader& parent, unsigned long long seed, double dt,
                         std::string* rig) {
  SensorConfig c;
  c.seed = seed;
  const YAML::Node n = parent.Get("sensors");
  if (!n.IsDefined()) return c;
  if (n.IsScalar()) {
    // a measured-state preset or a raw-sensor rig (docs/sensors.md)
    std::vector<std::string> names = SensorPresetNames();
    for (const std::string& r : RawRigNames()) names.push_back(r);
    const std::string name = parent.Choice("sensors", "perfect", names);
    RawSensorConfig raw;
    const bool is_rig = RawRig(name, &raw);
    if (is_rig) {
      *rig = name;
    } else {
      SensorPreset(name, &c);
    }
    const std::string error =
        is_rig ? ValidateRawSensorConfig(raw, dt) : ValidateSensorConfig(c, dt);
    if (!error.empty()) {
      std::ostringstream os;
      os << error << " (the " << (is_rig ? "rig" : "preset") << "'s value, with dt = " << dt
         << " s)";
      parent.Fail("sensors", n, os.str());
    }
    return c;
  } else {
    InputReader r = parent.Sub(n, "sensors");
    if (r.Has("preset")) {
      SensorPreset(r.Choice("preset", "perfect", SensorPresetNames()), &c);
    }
    c.seed = static_cast<unsigned long long>(
        r.Integer("seed", static_cast<long long>(seed), 0, std::numeric_limits<long long>::max()));
    for (int ch = 0; ch < kNumSensorChannels; ++ch) {
      const std::string name = SensorChannelName(ch);
      const YAML::Node cn = r.Get(name);
      if (!cn.IsDefined()) continue;
      InputReader m = r.Sub(cn, name);
      SensorChannel& s = c.channel[ch];
      s.rate = m.Number("rate", s.rate, 0.0, 1e9);
      s.latency = m.Number("latency", s.latency, 0.0, kMaxSensorLatency);
      s.noise = SensorAxes(m, "noise", s.noise);
      s.bias = SensorAxes(m, "bias", s.bias);
      s.random_walk = SensorAxes(m, "random_walk", s.random_walk);
      m.Finish();
    }
    // what the file says wins over the preset, and a refusal names the file's key
    const std::string error = ValidateSensorConfig(c, dt);
    if (!error.empty()) {
      const auto dot = error.find('.'), colon = error.find(": ");
      const std::string channel = error.substr(0, dot);
      const std::string field = error.substr(dot + 1, colon - dot - 1);
      const YAML::Node cn = n[channel];
      if (cn.IsDefined() && cn.IsMap() && cn[field].IsDefined()) {
        r.Sub(cn, channel).Fail(field, cn[field], error.substr(colon + 2));
      }
      std::ostringstream os;
      os << error << " (the preset's value, with dt = " << dt << " s)";
      if (n["preset"].IsDefined()) r.Fail("preset", n["preset"], os.str());
      parent.Fail("sensors", n, error);
    }
    r.Finish();
    return c;
  }
}

// `faults`: a list of {rotor: 1..4, type: loss | stuck | dead, at: s, eta: 0..1, ramp: s}
// (eta and ramp only for loss; eta required there). `at` may lie after the end of the flight
// (`--set duration=...` or a sweep over the duration must not break a fault scenario): such a
// fault never acts and metrics.json says so (`applied: false`). A fault that conflicts with an
// earlier one on its rotor (CheckRotorFaults) is refused at its own entry.
std::vector<RotorFault> ReadFaults(InputReader& parent) {
  std::vector<RotorFault> faults;
  YAML::Node n = parent.Get("faults");
  if (!n.IsDefined() || n.IsNull()) return faults;
  if (!n.IsSequence()) {
    parent.Fail("faults", n,
                "expected a list of {rotor: 1..4, type: loss|stuck|dead, at: s, eta, ramp}");
  }
  if (n.size() > 64) parent.Fail("faults", n, "at most 64 faults");
  for (std::size_t k = 0; k < n.size(); ++k) {
    InputReader f = parent.Sub(n[k], "faults[" + std::to_string(k) + "]");
    if (!n[k].IsMap()) f.Fail("rotor", n[k], "expected a map {rotor, type, at, ...}");
    RotorFault fault;
    for (const char* required : {"rotor", "type", "at"}) {
      if (!f.Has(required)) f.Fail(required, n[k], "required");
    }
    fault.rotor = static_cast<int>(f.Integer("rotor", 1, 1, 4)) - 1;
    const std::string type = f.Choice("type", "loss", {"loss", "stuck", "dead"});
    fault.type = type == "loss"    ? RotorFaultType::kLoss
                 : type == "stuck" ? RotorFaultType::kStuck
                                   : RotorFaultType::kDead;
    fault.at = f.Number("at", 0.0, 0.0, 1e9);
    if (fault.type == RotorFaultType::kLoss) {
      if (!f.Has("eta")) f.Fail("eta", n[k], "required for type loss (the final effectiveness)");
      fault.eta = f.Number("eta", 1.0, 0.0, 1.0);
      fault.ramp = f.Number("ramp", 0.0, 0.0, 1e9);
    } else {
      for (const char* loss_only : {"eta", "ramp"}) {
        if (f.Has(loss_only)) f.Fail(loss_only, n[k][loss_only], "only for type loss");
      }
    }
    f.Finish();
    faults.push_back(fault);
    const std::string error = CheckRotorFaults(faults);
    if (!error.empty()) f.Fail("rotor", n[k]["rotor"], error);
  }
  return faults;
}

Scenario ReadScenario(InputReader r) {
  const YAML::Node& root = r.node();
  Scenario s;
  s.file = r.file();
  s.dir = r.dir();
  s.name = r.String("name", fs::path(s.file).stem().string());
  // The name becomes the output folder out/<name>: a plain file name, never "." or "..".
  if (s.name.empty() || s.name == "." || s.name == ".." ||
      s.name.find_first_of("/\\") != std::string::npos ||
      std::any_of(s.name.begin(), s.name.end(),
                  [](char c) { return static_cast<unsigned char>(c) < 0x20 || c == 0x7f; })) {
    r.Fail("name", root["name"],
           "must be a non-empty file name without '/', '\\' or control characters, not '.' or "
           "'..', got '" + s.name + "'");
  }
  s.description = r.String("description", "");
  s.model = r.ExistingFile("model", DefaultModelPath());
  if (const std::string error = CheckMjcfFiles(s.model); !error.empty()) {
    r.Fail("model", root["model"], error);
  }
  // The keys a later stage may still refuse (Where): their line, else the file's first key's.
  for (const char* k : {"model", "mismatch", "controller", "battery", "wind", "air", "sensors"}) {
    s.where[k] = r.Where(k, root[k].IsDefined() ? root[k] : root);
  }
  s.mass = r.OptionalNumber("mass", 0.0, 1000.0, /*lo_open=*/true);
  s.controller_mass = r.OptionalNumber("controller_mass", 0.0, 1000.0, true);
  s.mismatch = ReadMismatch(r);
  if (YAML::Node n = r.Get("controller"); n.IsDefined() && n.IsMap()) {
    ReadPluginLaw(r, n, &s);
  } else {
    s.controller = r.Choice("controller", "bsmc", {"bsmc", "smc", "bsc"});
    ControlLaw law = ControlLaw::kBsmc;
    if (!ParseControlLaw(s.controller, &law)) r.Fail("controller", n, "unknown controller");
    s.gains = Gains::Default(law);
    YAML::Node gn = r.Get("gains");
    s.gains_file = r.ExistingFile("gains");
    if (!s.gains_file.empty()) {
      s.gains = LoadGains(s.gains_file, law);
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
      InputReader g = r.Sub(go, "gains_override");
      for (const std::string& k : g.Keys()) {
        YAML::Node v = g.Get(k);
        if (!v.IsDefined()) {
          // `k_q:` with no value: an unknown gain is still unknown, a known one needs a number
          // (at the key's line: an empty value's own mark is where the next token starts)
          YAML::Node at;
          for (auto it = go.begin(); it != go.end(); ++it) {
            if (it->first.Scalar() == k) at = it->first;
          }
          // (the probe's value is not the user's: only its "unknown gain key" is reported)
          Gains probe = s.gains;
          const std::string error = probe.Apply({{k, "1"}});
          g.Fail(k, at, error.rfind("unknown gain key", 0) == 0 ? error : "has no value");
        }
        const std::string error = s.gains.Apply({{k, g.ToScalar(k, v)}});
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
  s.wind = ReadWind(r, s.seed);
  s.air = ReadAir(r, s.seed, &s.air_enabled);
  {
    YAML::Node n = r.Get("actuation");
    const std::string a = r.Choice("actuation", "ideal", {"ideal", "bldc"});
    if (!ParseActuationMode(a, &s.actuation)) r.Fail("actuation", n, "unknown mode");
  }
  if (YAML::Node n = r.Get("battery"); n.IsDefined()) {
    if (s.actuation != ActuationMode::kBldc) {
      r.Fail("battery", n, std::string("needs 'actuation: bldc' (the battery supplies the motors; "
                                       "actuation is '") + ToString(s.actuation) + "')");
    }
    s.battery = ReadBattery(r, n);
  }
  s.duration = r.Number("duration", 20.0, 0.0, 36000.0, true);
  s.dt = r.Number("dt", 1e-3, 1e-6, 0.05);
  if (s.duration / s.dt > 1e8) r.Fail("duration", root["duration"], "more than 1e8 steps");
  if (s.dt > s.duration) {
    std::ostringstream os;
    os << "must not exceed 'duration' (" << s.duration << " s), got " << s.dt << " s";
    r.Fail("dt", root["dt"].IsDefined() ? root["dt"] : root["duration"], os.str());
  }
  s.wind.duration = std::max(s.wind.duration, s.duration + 1.0);  // Dryden table covers the run
  CheckWind(r, s.wind);
  if (s.air_enabled) {
    s.air.duration = std::max(s.air.duration, s.duration + 1.0);  // the table covers the run
    CheckAir(r, s.air);
  }
  s.faults = ReadFaults(r);
  s.integrator = r.Choice("integrator", "rk4", {"rk4", "euler"});
  ReadControlTiming(r, &s);
  s.sensors = ReadSensors(r, s.seed, s.dt, &s.rig);
  s.estimator = r.Choice("estimator", "truth", {"truth", "complementary", "ekf"});
  if (s.rig.empty() && s.estimator != "truth") {
    r.Fail("estimator", root["estimator"],
           "'" + s.estimator + "' needs raw sensors: set 'sensors' to a rig (pose_imu | "
           "gnss_imu; docs/sensors.md)");
  }
  if (!s.rig.empty() && s.estimator == "truth") {
    r.Fail("sensors", root["sensors"],
           "the rig '" + s.rig + "' gives raw samples, which the law cannot read: set "
           "'estimator' to complementary or ekf");
  }
  if ((!s.sensors.Perfect() || !s.rig.empty()) && s.control_rate == 0.0) {
    const YAML::Node& sn = root["sensors"];
    r.Fail("sensors", sn.IsDefined() ? sn : root,
           "a sensor other than perfect needs a sampled controller: set 'control_rate' to a rate "
           "in Hz (it is 'stage', the law at every integrator stage on the true state)");
  }
  YAML::Node init = r.Get("initial");
  if (init.IsDefined()) {
    InputReader i = r.Sub(init, "initial");
    s.initial.position = i.Vec3("position", s.initial.position);
    s.initial.euler = i.Vec3("euler", s.initial.euler);
    // The ground is Z = 0 on both plants: the status rules' (docs/metrics.md) and the floor of
    // models/scene.xml. A start below it "crashes" at t = 0, a result no one asked for.
    if (s.initial.position.z() < 0.0) {
      std::ostringstream os;
      os << "Z = " << s.initial.position.z()
         << " m is below the ground (Z = 0 m): the flight would end 'crashed' at t = 0";
      i.Fail("position", init["position"], os.str());
    }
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
    InputReader v = r.Sub(video, "video");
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
    InputReader l = r.Sub(logn, "log");
    s.log_rate = l.Number("rate", s.log_rate, 0.0, 1e6, /*lo_open=*/true);
    l.Finish();
  }
  {
    // The time series is streamed to disk (apps/io/outputs.h, CsvStream), so memory stays flat;
    // the limit keeps a typo in the duration from filling the disk: refused up front.
    const double rows = std::floor(s.duration * std::min(s.log_rate, 1.0 / s.dt)) + 2.0;
    if (rows > kMaxLoggedRows) {
      std::ostringstream os;
      os << "duration x rate gives " << static_cast<long long>(rows)
         << " rows of timeseries.csv, more than the limit "
         << static_cast<long long>(kMaxLoggedRows)
         << " (a CSV file of several GB); lower log.rate or the duration";
      if (logn.IsDefined() && logn.IsMap() && logn["rate"].IsDefined()) {
        r.Sub(logn, "log").Fail("rate", logn["rate"], os.str());
      }
      r.Fail("duration", root["duration"].IsDefined() ? root["duration"] : root, os.str());
    }
  }
  YAML::Node figs = r.Get("figures");
  if (figs.IsDefined() && figs.IsScalar()) {
    s.figures = r.Bool("figures", true);  // `figures: false`, as in a study file
  } else if (figs.IsDefined()) {
    InputReader f = r.Sub(figs, "figures");
    s.figures = f.Bool("enabled", true);
    f.Finish();
  }
  r.Finish();

  YAML::Emitter out;
  out << root;
  s.resolved_yaml = out.c_str();
  return s;
}

}  // namespace

std::string Where(const Scenario& s, const std::string& key) {
  const auto it = s.where.find(key);
  if (it != s.where.end()) return it->second;
  return s.file + ": key '" + key + "': ";
}

Scenario ParseScenario(const std::string& yaml_text, const std::string& file,
                       const std::string& dir, const std::vector<std::string>& overrides,
                       const std::string& set_dir) {
  return ReadScenario(InputReader::Parse(yaml_text, file, dir, overrides, set_dir));
}

Scenario LoadScenario(const std::string& path, const std::vector<std::string>& overrides) {
  return ReadScenario(InputReader::Load(path, overrides, "scenario file"));
}

Scenario LoadScenarioFileRelative(const std::string& path,
                                  const std::vector<std::string>& overrides) {
  const fs::path dir = fs::path(path).parent_path();
  return ReadScenario(InputReader::Load(path, overrides, "scenario file",
                                        dir.empty() ? std::string(".") : dir.string()));
}

}  // namespace quadsim
