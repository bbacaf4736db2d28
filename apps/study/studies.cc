#include "apps/study/studies.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>
#include <tuple>

#include "apps/io/input_error.h"
#include "apps/io/outputs.h"
#include "apps/study/isolated_flight.h"
#include "controller/sim/analytic_flight_plant.h"
#include "controller/sim/columns.h"
#include "controller/sim/flight.h"
#include "controller/control/flight_loop.h"
#include "controller/sim/metrics.h"
#include "apps/run/model_cache.h"
#include "plugin/quad_model.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

// The plant airframe of a scenario: what the MJCF says, with its mass and mode.
Airframe PlantAirframe(const Scenario& s) {
  try {
    return CachedAirframe(s.model, s.mass, s.actuation);
  } catch (const ModelError& e) {
    throw ScenarioError(Where(s, "model") + e.what());
  }
}

// Tracks max |p - p_des| over [t_from, end].
struct FinalErrorTracker {
  double t_from = 0.0;
  double value = NAN;
  void Add(double t, const Eigen::Vector3d& p, const Eigen::Vector3d& p_des) {
    if (t + 1e-9 < t_from) return;
    const double e = (p - p_des).norm();
    if (!std::isfinite(e)) {
      value = INFINITY;
    } else if (!(value >= e)) {  // NaN (first sample) or larger
      value = e;
    }
  }
};

long long TraceStride(const Scenario& s, double trace_dt) {
  return std::max<long long>(1, std::llround(trace_dt / s.dt));
}

// The flight's metrics as the studies tabulate them.
void FillMetrics(const MetricsResult& mr, Flight* f) {
  f->status = mr.status;
  f->status_time = std::isfinite(mr.status_time) ? mr.status_time : -1.0;
  f->status_reason = mr.status_reason;
  for (int c = 0; c < kNumChannels; ++c) {
    f->iae[c] = mr.channel[c].iae;
    f->ise[c] = mr.channel[c].ise;
    f->itae[c] = mr.channel[c].itae;
    f->itse[c] = mr.channel[c].itse;
  }
  f->chattering = mr.chattering;
  f->peak_rotor_speed = mr.peak_omega.maxCoeff();
  f->time_saturated = mr.time_saturated.maxCoeff();
}

// The study's view of a flight's samples: final error and the decimated trace.
class StudyObserver : public FlightObserver {
 public:
  StudyObserver(const Scenario& s, const FlyOptions& o, Flight* f)
      : f_(f), final_error_(o.final_error), trace_(o.trace_dt > 0.0),
        stride_(trace_ ? TraceStride(s, o.trace_dt) : 1), columns_(ColumnIndices(TraceColumns())) {
    fe_.t_from = s.duration * (1.0 - o.final_window);
    if (trace_) f_->trace.columns = TraceColumns();
  }
  void OnSample(const FlightSample& sample, long long k, bool last) override {
    if (final_error_) fe_.Add(sample.t, sample.x.p_W, sample.log.ref.p);
    if (trace_ && (k % stride_ == 0 || last)) {
      AppendColumns({sample, Eigen::Vector3d::Zero()}, columns_, &f_->trace.data);
    }
  }
  double final_error() const { return fe_.value; }

 private:
  Flight* f_;
  bool final_error_, trace_;
  long long stride_;
  std::vector<int> columns_;  // TraceColumns() in the schema
  FinalErrorTracker fe_;
};

Flight FlyAnalytic(const Scenario& s, const FlyOptions& o) {
  Flight f;
  f.duration = s.duration;
  const Airframe nominal = PlantAirframe(s);  // what the controller is told
  std::unique_ptr<FlightLoop> loop = MakeFlightLoop(s, nominal);
  // The true vehicle: the nominal one with the scenario's mismatch (as the MuJoCo model gets it).
  const Airframe plant_af = s.mismatch.IsNone() ? nominal : s.mismatch.Apply(nominal);
  if (const std::string invalid = plant_af.Validate(); !invalid.empty()) {
    throw ScenarioError(Where(s, "mismatch") + "the true airframe is invalid: " + invalid);
  }
  std::unique_ptr<Disturbance> wind;
  if (s.wind.type != "none") {
    std::string error;
    wind = s.wind.Make(&error);
    if (!wind) throw ScenarioError(Where(s, "wind") + error);
  }
  std::unique_ptr<AirField> air;
  std::unique_ptr<Aerodynamics> aero;
  if (s.air_enabled) {
    std::string error;
    air = s.air.Make(&error);
    if (!air) throw ScenarioError(Where(s, "air") + error);
    AeroParams params;
    try {
      params = CachedModel(s.model)->aero_params();
    } catch (const ModelError& e) {
      throw ScenarioError(Where(s, "model") + e.what());
    }
    aero = std::make_unique<Aerodynamics>(params, air.get());
  }
  const RotorFaults faults(s.faults);  // the scenario's rotor faults, as on MuJoCo
  AnalyticFlightPlant plant(plant_af, wind.get(), aero.get(), &faults,
                            s.battery ? &*s.battery : nullptr);
  FlightSpec spec;
  spec.duration = s.duration;
  spec.dt = s.dt;
  spec.x0.p_W = s.initial.position;
  spec.x0.euler = s.initial.euler;
  spec.omega0 = s.initial.rotor_speeds ? *s.initial.rotor_speeds
                                       : Eigen::Vector4d::Constant(plant_af.HoverSpeed());
  spec.control_rate = s.control_rate;
  spec.control_delay = s.control_delay;
  std::unique_ptr<StateSensor> sensor = MakeSensor(s);  // sensors: the same as quadsim run
  spec.sensor = sensor.get();
  spec.cancel = o.cancel;
  StudyObserver observer(s, o, &f);
  const FlightOutcome out = Fly(&plant, loop.get(), spec, {&observer});
  f.t_end = out.t_end;
  FillMetrics(out.metrics, &f);
  f.final_error = f.ok() && o.final_error ? observer.final_error() : NAN;
  return f;
}

Flight FlyMujoco(const Scenario& s, const FlyOptions& o) {
  Flight f;
  f.duration = s.duration;
  StudyObserver observer(s, o, &f);  // final error and trace, as on the analytic plant
  RunOptions ro;
  ro.keep_timeseries = false;
  ro.cancel = o.cancel;
  ro.observer = &observer;
  Scenario headless = s;
  headless.video.enabled = false;
  RunResult r = RunScenario(headless, ro);
  f.status = r.status;
  f.status_time = r.status_time;
  f.error = r.error;
  if (r.status == FlightStatus::kError) {
    f.trace = TimeSeries();
    return f;
  }
  f.t_end = r.t_end;
  FillMetrics(r.flight, &f);
  f.final_error = f.ok() && o.final_error ? observer.final_error() : NAN;
  return f;
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
  return q + "'";
}

std::string TempPath(const std::string& path, const std::string& what) {
  static std::atomic<int> counter{0};
  const fs::path p(path);
  return (p.parent_path() / ("." + p.filename().string() + "." + what + "." +
                             std::to_string(getpid()) + "." + std::to_string(counter++)))
      .string();
}

// Writes the trace as a gnuplot data file (NaN for non-finite values).
void WriteTraceData(const std::string& path, const TimeSeries& ts) {
  const std::size_t n = ts.columns.size();
  char buf[32];
  std::string text;
  for (std::size_t r = 0; r < ts.rows(); ++r) {
    for (std::size_t c = 0; c < n; ++c) {
      const double v = ts.data[r * n + c];
      if (c) text += ' ';
      if (std::isfinite(v)) {
        std::snprintf(buf, sizeof buf, "%.9g", v);
        text += buf;
      } else {
        text += "NaN";
      }
    }
    text += '\n';
  }
  WriteFileAtomic(path, text);
}

// Distinct colours for up to 8 curves, then cycling.
const char* Colour(std::size_t i) {
  static const char* kColours[] = {"#d95f02", "#1b9e77", "#7570b3", "#e7298a",
                                   "#66a61e", "#e6ab02", "#a6761d", "#1f78b4"};
  return kColours[i % 8];
}

}  // namespace

Airframe StudyPlantAirframe(const Scenario& s) {
  const Airframe nominal = PlantAirframe(s);
  return s.mismatch.IsNone() ? nominal : s.mismatch.Apply(nominal);
}

const char* ToString(StudyPlant plant) {
  return plant == StudyPlant::kAnalytic ? "analytic" : "mujoco";
}

bool ParseStudyPlant(const std::string& text, StudyPlant* plant) {
  if (text == "mujoco") {
    *plant = StudyPlant::kMujoco;
  } else if (text == "analytic") {
    *plant = StudyPlant::kAnalytic;
  } else {
    return false;
  }
  return true;
}

const std::vector<std::string>& TraceColumns() {
  static const std::vector<std::string> kColumns = {
      "t", "x", "y", "z", "phi", "theta", "psi", "x_des", "y_des", "z_des", "phi_des",
      "theta_des", "psi_des", "T", "tau_phi", "tau_theta", "tau_psi", "w1", "w2", "w3", "w4"};
  return kColumns;
}

Flight Fly(const Scenario& s, const FlyOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  Flight f;
  if (o.isolation == FlyOptions::Isolation::kAll ||
      (o.isolation == FlyOptions::Isolation::kLibraryLaws && s.law)) {
    // a library law runs native code in the process: in a child, a crash costs this flight only
    f = FlyIsolated(s, o);
  } else if (o.plant == StudyPlant::kAnalytic) {
    try {
      f = FlyAnalytic(s, o);
    } catch (const ScenarioError&) {
      throw;
    } catch (const std::exception& e) {
      f = Flight();
      f.duration = s.duration;
      f.status = FlightStatus::kError;
      f.error = e.what();
    }
  } else {
    f = FlyMujoco(s, o);
  }
  // every failed flight says why in runs.csv's status_reason, an internal error too
  if (f.status == FlightStatus::kError && f.status_reason.empty()) f.status_reason = f.error;
  f.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return f;
}

nlohmann::json FlightJson(const Flight& f) {
  nlohmann::json j;
  j["status"] = ToString(f.status);
  j["status_time"] = f.status_time >= 0 ? nlohmann::json(f.status_time) : nlohmann::json();
  j["status_reason"] = f.status_reason;
  if (!f.error.empty()) j["error"] = f.error;
  j["duration"] = f.duration;
  j["t_end"] = f.t_end;
  const char* kSets[] = {"iae", "ise", "itae", "itse"};
  const Channels* sets[] = {&f.iae, &f.ise, &f.itae, &f.itse};
  for (int k = 0; k < 4; ++k) {
    nlohmann::json m = nlohmann::json::object();
    for (int c = 0; c < kNumChannels; ++c) m[ChannelName(c)] = (*sets[k])[c];
    j[kSets[k]] = m;
  }
  j["iae_total"] = f.iae_total();
  j["chattering"] = {{"T", f.chattering[0]},
                     {"tau_phi", f.chattering[1]},
                     {"tau_theta", f.chattering[2]},
                     {"tau_psi", f.chattering[3]}};
  j["peak_rotor_speed"] = f.peak_rotor_speed;
  j["time_saturated"] = f.time_saturated;
  j["final_error"] = std::isfinite(f.final_error) ? nlohmann::json(f.final_error)
                                                  : nlohmann::json();
  j["wall_time"] = f.wall_time;
  return j;
}

void RunGnuplot(const std::string& anchor_path, const std::string& script) {
  const std::string file = TempPath(anchor_path, "gp");
  WriteFileAtomic(file, script);
  const std::string cmd = "gnuplot " + Quote(file) + " >/dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  std::remove(file.c_str());
  if (rc != 0) {
    throw OutputError(GnuplotFailureText(fs::path(anchor_path).parent_path().string(),
                                         anchor_path));
  }
}

namespace {

// Writes each curve's data file; returns their names (removed by the caller).
std::vector<std::string> WriteCurveData(const std::string& path,
                                        const std::vector<OverlayCurve>& curves) {
  std::vector<std::string> files;
  try {
    for (std::size_t i = 0; i < curves.size(); ++i) {
      files.push_back(TempPath(path, "dat" + std::to_string(i)));
      WriteTraceData(files.back(), *curves[i].trace);
    }
  } catch (...) {
    for (const auto& f : files) std::remove(f.c_str());
    throw;
  }
  return files;
}

// Renders `body` (plot commands writing to the output named by the caller) into `path`
// atomically: gnuplot writes a temporary PNG that is renamed when complete.
void RenderAtomic(const std::string& path, const std::vector<std::string>& data_files,
                  const std::string& header, const std::string& body) {
  const std::string tmp = TempPath(path, "png");
  std::ostringstream gp;
  gp << header << "set output " << Quote(tmp) << "\n" << body << "unset output\n";
  try {
    RunGnuplot(path, gp.str());
  } catch (...) {
    for (const auto& f : data_files) std::remove(f.c_str());
    std::remove(tmp.c_str());
    throw;
  }
  for (const auto& f : data_files) std::remove(f.c_str());
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    std::remove(tmp.c_str());
    throw OutputError(path + ": cannot rename: " + ec.message());
  }
}

}  // namespace

std::vector<std::size_t> DistinctReferences(const std::vector<OverlayCurve>& curves,
                                            const std::vector<std::string>& columns) {
  auto same = [&](const TimeSeries& a, const TimeSeries& b) {
    if (a.rows() != b.rows()) return false;
    for (const std::string& name : columns) {
      const int ca = a.Index(name), cb = b.Index(name);
      if ((ca < 0) != (cb < 0)) return false;  // a column one trace has and the other not
      if (ca < 0) continue;                     // in neither: nothing to compare
      for (std::size_t r = 0; r < a.rows(); ++r) {
        if (a.At(r, ca) != b.At(r, cb)) return false;
      }
    }
    return true;
  };
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < curves.size(); ++i) {
    bool seen = false;
    for (std::size_t j : out) seen = seen || same(*curves[j].trace, *curves[i].trace);
    if (!seen) out.push_back(i);
  }
  return out;
}

namespace {

// The dashed reference curves of an overlay: one black 'reference' when all curves share it,
// else one per distinct reference in its curve's colour. `using` is the data columns' spec.
std::string ReferenceCurves(const std::vector<std::string>& files,
                            const std::vector<OverlayCurve>& curves,
                            const std::vector<std::size_t>& distinct,
                            const std::function<std::string(std::size_t)>& using_cols) {
  std::ostringstream os;
  for (std::size_t n = 0; n < distinct.size(); ++n) {
    const std::size_t i = distinct[n];
    os << (n == 0 ? "" : ", ") << Quote(files[i]) << " using " << using_cols(i)
       << " with lines lw 2 dt 2 lc rgb '" << (distinct.size() == 1 ? "black" : Colour(i))
       << "' title "
       << Quote(distinct.size() == 1 ? std::string("reference")
                                     : "reference, " + EscapeEnhanced(curves[i].title));
  }
  return os.str();
}

}  // namespace

void WriteOverlayFigure(const std::string& path, const std::string& title,
                        const std::vector<OverlayCurve>& curves,
                        const std::vector<OverlayPanel>& panels, double t0, double t1) {
  if (curves.empty() || panels.empty()) return;
  const std::vector<std::string> files = WriteCurveData(path, curves);
  auto col = [&](std::size_t curve, const std::string& name) {
    const int c = curves[curve].trace->Index(name);
    if (c < 0) throw OutputError(path + ": no column '" + name + "' in the trace");
    return std::to_string(c + 1);
  };
  std::ostringstream hdr, body;
  const int height = std::max(500, 300 * static_cast<int>(panels.size()));
  hdr << "set terminal pngcairo size 1200," << height << " enhanced font 'Sans,11'\n"
      << "set datafile missing 'NaN'\nset grid\nset key outside right top box opaque\n";
  if (t1 > t0) hdr << "set xrange [" << t0 << ":" << t1 << "]\n";
  body << "set multiplot layout " << panels.size() << ",1 title "
       << Quote(EscapeEnhanced(title)) << "\n";
  for (std::size_t p = 0; p < panels.size(); ++p) {
    const OverlayPanel& panel = panels[p];
    body << "set ylabel " << Quote(panel.ylabel) << "\n"
         << "set xlabel " << (p + 1 == panels.size() ? Quote("time t [s]") : "''") << "\n"
         << "plot ";
    bool first = true;
    if (!panel.reference.empty()) {
      body << ReferenceCurves(files, curves, DistinctReferences(curves, {panel.reference}),
                              [&](std::size_t i) { return "1:" + col(i, panel.reference); });
      first = false;
    }
    for (std::size_t i = 0; i < curves.size(); ++i) {
      body << (first ? "" : ", ") << Quote(files[i]) << " using 1:" << col(i, panel.column)
           << " with lines lw 1.5 lc rgb '" << Colour(i) << "' title "
           << Quote(EscapeEnhanced(curves[i].title));
      first = false;
    }
    body << "\n";
  }
  body << "unset multiplot\n";
  RenderAtomic(path, files, hdr.str(), body.str());
}

void WritePath3dFigure(const std::string& path, const std::string& title,
                       const std::vector<OverlayCurve>& curves) {
  if (curves.empty()) return;
  const std::vector<std::string> files = WriteCurveData(path, curves);
  auto cols = [&](std::size_t curve, const std::string& a, const std::string& b,
                  const std::string& c) {
    const TimeSeries& ts = *curves[curve].trace;
    return std::to_string(ts.Index(a) + 1) + ":" + std::to_string(ts.Index(b) + 1) + ":" +
           std::to_string(ts.Index(c) + 1);
  };
  std::ostringstream hdr, body;
  hdr << "set terminal pngcairo size 1100,900 enhanced font 'Sans,11'\n"
      << "set datafile missing 'NaN'\nset grid\nset key outside right top box opaque\n";
  body << "set title " << Quote(EscapeEnhanced(title)) << "\n"
       << "set xlabel 'X [m]'\nset ylabel 'Y [m]'\nset zlabel 'Z [m]' rotate parallel\n"
       << "set view 60,30\nset ticslevel 0\n"
       << "splot "
       << ReferenceCurves(files, curves, DistinctReferences(curves, {"x_des", "y_des", "z_des"}),
                          [&](std::size_t i) { return cols(i, "x_des", "y_des", "z_des"); });
  for (std::size_t i = 0; i < curves.size(); ++i) {
    body << ", " << Quote(files[i]) << " using " << cols(i, "x", "y", "z")
         << " with lines lw 1.5 lc rgb '" << Colour(i) << "' title "
         << Quote(EscapeEnhanced(curves[i].title));
  }
  body << "\n";
  RenderAtomic(path, files, hdr.str(), body.str());
}

std::vector<OverlayPanel> PositionPanels() {
  return {{"X [m]", "x", "x_des"}, {"Y [m]", "y", "y_des"}, {"Z [m]", "z", "z_des"}};
}

std::vector<OverlayPanel> AttitudePanels() {
  return {{"roll {/Symbol f} [rad]", "phi", ""},
          {"pitch {/Symbol q} [rad]", "theta", ""},
          {"yaw {/Symbol y} [rad]", "psi", "psi_des"}};
}

std::vector<OverlayPanel> ControlPanels() {
  return {{"thrust T [N]", "T", ""},
          {"{/Symbol t}_{/Symbol f} [N m]", "tau_phi", ""},
          {"{/Symbol t}_{/Symbol q} [N m]", "tau_theta", ""},
          {"{/Symbol t}_{/Symbol y} [N m]", "tau_psi", ""}};
}

std::string FormatFixed(double v, int digits) {
  if (!std::isfinite(v)) return std::isnan(v) ? "" : (v > 0 ? "inf" : "-inf");
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

std::string CsvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string LawCallTimeLimitText(const std::string& library, const char* function, double t,
                                 double limit) {
  char text[160];
  int n = std::snprintf(text, sizeof text, " did not return within its time limit of %g s wall "
                        "(--time-limit)", limit);
  if (std::isfinite(t) && t >= 0.0 && n > 0 && n < static_cast<int>(sizeof text)) {
    std::snprintf(text + n, sizeof text - n, ", at t = %.10g s", t);
  }
  return "control law library '" + library + "': " +
         (function != nullptr ? std::string(function) : std::string("a call")) + text;
}

}  // namespace quadsim
