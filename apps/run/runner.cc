#include "apps/run/runner.h"

#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "apps/io/input_reader.h"
#include "apps/io/outputs.h"
#include "apps/run/model_cache.h"
#include "apps/run/video_module.h"
#include "controller/control/flight_loop.h"
#include "controller/estimation/estimator.h"
#include "controller/sensors/measured_state.h"
#include "controller/sim/columns.h"
#include "controller/sim/flight.h"
#include "controller/sim/metrics.h"
#include "controller/tune/parallel_for.h"
#include "plugin/mujoco_plant.h"
#include "plugin/quad_model.h"

namespace quadsim {
namespace {

namespace fs = std::filesystem;

// True when some pair of geoms may collide: an explicit <pair>, or two geoms on bodies that can
// move relative to each other whose contype/conaffinity bits match (MuJoCo's own filter; the
// shipped quadrotors' geoms are visual only, so only the floor is collidable and nothing can).
bool ContactPossible(const mjModel* m) {
  if (m->npair > 0) return true;
  for (int a = 0; a < m->ngeom; ++a) {
    for (int b = a + 1; b < m->ngeom; ++b) {
      const int wa = m->body_weldid[m->geom_bodyid[a]];
      const int wb = m->body_weldid[m->geom_bodyid[b]];
      if (wa == wb) continue;  // same rigid body, or both static
      if ((m->geom_contype[a] & m->geom_conaffinity[b]) ||
          (m->geom_contype[b] & m->geom_conaffinity[a])) {
        return true;
      }
    }
  }
  return false;
}

// True when the constraint solver can have work besides contacts: equality constraints,
// joint or tendon limits, friction loss (none in the shipped models: one free joint).
bool OtherConstraintsPossible(const mjModel* m) {
  if (m->neq > 0) return true;
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_limited[j]) return true;
  }
  for (int i = 0; i < m->nv; ++i) {
    if (m->dof_frictionloss[i] > 0) return true;
  }
  for (int t = 0; t < m->ntendon; ++t) {
    if (m->tendon_limited[t] || m->tendon_frictionloss[t] > 0) return true;
  }
  return false;
}

// A refusal of the model stage (MakeModel): the key and the problem; the message is composed
// per scenario (Where), so that many scenarios can share one check (ValidateScenarios).
struct ModelRefused {
  std::string key, what;
};

// The per-run model: a clone of the file's model with the scenario's mass, mode and integrator.
// `headless` (no video): see the end.
// The model a run flies: the true vehicle (with the scenario's `mismatch`). `nominal` (when
// given) receives the airframe before the mismatch: what the controller is told.
// Throws ModelRefused.
std::unique_ptr<QuadModel> BuildModel(const Scenario& s, bool headless, Airframe* nominal) {
  InstallCallbacks();
  std::unique_ptr<QuadModel> quad;
  try {
    quad = CachedPreparedModel(s.model, s.mass, s.actuation)->Clone();
  } catch (const ModelError& e) {
    throw ModelRefused{"model", e.what()};
  }
  if (nominal != nullptr) *nominal = quad->airframe();
  if (!s.mismatch.IsNone()) {
    try {
      quad->SetMismatch(s.mismatch);
    } catch (const ModelError& e) {
      throw ModelRefused{"mismatch", e.what()};
    }
  }
  mjModel* m = quad->mutable_model();
  m->opt.timestep = s.dt;
  m->opt.integrator = s.integrator == "euler" ? mjINT_EULER : mjINT_RK4;
  // Speed, exactly: when no two geoms can ever touch, MuJoCo's collision pass (a quarter of a
  // step's cost: broadphase with an eigen-decomposition per stage) can only find nothing.
  const bool contact = ContactPossible(m);
  if (!contact) m->opt.disableflags |= mjDSBL_CONTACT;
  // Likewise the whole constraint stage when nothing can constrain the motion.
  if (!contact && !OtherConstraintsPossible(m)) {
    m->opt.disableflags |= mjDSBL_CONSTRAINT;
    // The default stack (sized for njmax constraints: 1.3 M numbers, 10 MB, for this model) is
    // then never used beyond a few nv-sized scratch arrays; zeroing and first-touching it in
    // mj_makeData was ~10 % of a 20 s flight. A MuJoCo stack overflow would be an mju_error,
    // i.e. a run with status "error", never a silent change.
    m->nstack = std::min(m->nstack, 1000 + 100 * (m->nv + m->nu + m->na) * (m->nv + 1));
  }
  // Headless and nothing can touch: the geoms, cameras and lights are visual only (no contact,
  // no fluid forces: density = viscosity = 0), and nothing reads their poses without a
  // renderer, so this run's private copy hides them from the pipeline (mj_kinematics and
  // mj_camlight then skip them; the per-run copy is never rendered, saved or cloned). Exact:
  // the flight is bit-identical; it saves about a sixth of a step.
  if (headless && !contact && m->opt.density == 0 && m->opt.viscosity == 0) {
    m->ngeom = 0;
    m->ncam = 0;
    m->nlight = 0;
  }
  return quad;
}

// BuildModel; a refusal throws ScenarioError naming the file, the key's line and the key.
std::unique_ptr<QuadModel> MakeModel(const Scenario& s, bool headless = false,
                                     Airframe* nominal = nullptr) {
  try {
    return BuildModel(s, headless, nominal);
  } catch (const ModelRefused& r) {
    throw ScenarioError(Where(s, r.key) + r.what);
  }
}

std::unique_ptr<Disturbance> MakeWind(const Scenario& s) {
  if (s.wind.type == "none") return nullptr;
  std::string error;
  std::unique_ptr<Disturbance> wind = s.wind.Make(&error);
  if (!wind) throw ScenarioError(Where(s, "wind") + error);
  return wind;
}

// The moving air of the scenario's `air` map (null when absent), and the aerodynamics it acts
// through with the model's coefficients.
std::unique_ptr<AirField> MakeAir(const Scenario& s) {
  if (!s.air_enabled) return nullptr;
  std::string error;
  std::unique_ptr<AirField> air = s.air.Make(&error);
  if (!air) throw ScenarioError(Where(s, "air") + error);
  return air;
}

// The time series is written once, front to back; on first touch every 4 KiB page is a fault,
// which on a virtual machine cost ~50 us each here (0.1 s for a 20 s flight at 1 kHz, as much as
// a third of the flight). Transparent huge pages (when the kernel offers them on request) make
// that a few hundred faults. Only a hint: without THP nothing changes.
void AdviseHugePages(void* p, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  const std::uintptr_t a = reinterpret_cast<std::uintptr_t>(p);
  const std::uintptr_t b = (a + kHuge - 1) & ~(kHuge - 1), e = (a + bytes) & ~(kHuge - 1);
  if (e > b) madvise(reinterpret_cast<void*>(b), e - b, MADV_HUGEPAGE);
#else
  (void)p;
  (void)bytes;
#endif
}

// Thrown by YamlToJson past its node budget.
struct EchoTooLarge {};

// YAML (the resolved scenario) as JSON: numbers and booleans typed, the rest strings. JSON has
// no aliases, so every alias becomes a copy: at most `*budget` nodes are written (the reader
// bounds a scenario's expanded size by the same kMaxExpandedNodes), else EchoTooLarge.
nlohmann::json YamlToJson(const YAML::Node& n, std::size_t* budget) {
  if (*budget == 0) throw EchoTooLarge{};
  --*budget;
  if (n.IsMap()) {
    nlohmann::json j = nlohmann::json::object();
    for (auto it = n.begin(); it != n.end(); ++it) {
      j[it->first.Scalar()] = YamlToJson(it->second, budget);
    }
    return j;
  }
  if (n.IsSequence()) {
    nlohmann::json j = nlohmann::json::array();
    for (const auto& e : n) j.push_back(YamlToJson(e, budget));
    return j;
  }
  if (n.IsScalar()) {
    long long i = 0;
    double d = 0;
    bool b = false;
    if (n.Tag() != "!") {  // quoted scalars stay strings
      if (YAML::convert<long long>::decode(n, i)) return i;
      if (YAML::convert<double>::decode(n, d) && std::isfinite(d)) return d;
      if (YAML::convert<bool>::decode(n, b)) return b;
    }
    return n.Scalar();
  }
  return nullptr;
}

// NaN (not applicable) becomes absent; the rest is a number.
void PutIfFinite(nlohmann::json* obj, const std::string& key, double v) {
  if (std::isfinite(v)) (*obj)[key] = v;
}

// The frame body's mass [kg] (what the scenario key `mass` sets).
double BodyMass(const QuadModel& q) { return q.model()->body_mass[q.body_id()]; }

AirframeReport MakeAirframeReport(const Scenario& s, const QuadModel& flown,
                                  const FlightLoop& loop) {
  AirframeReport rep;
  const Airframe& a = flown.airframe();
  if (const std::string w = a.HoverWarning(); !w.empty()) rep.warnings.push_back(w);
  // Thrust the reference asks for, m |a_ref + g e_z| (wind and the transient to the reference
  // not counted), sampled at up to 20000 points of the run, against the rotors' maximum.
  const double t_max = 4.0 * a.k_t * a.MaxSteadyRotorSpeed() * a.MaxSteadyRotorSpeed();
  const long long n = std::min<long long>(20000, std::llround(s.duration / s.dt));
  double need = 0.0, t_need = 0.0;
  for (long long k = 0; k <= n; ++k) {
    const double t = s.duration * static_cast<double>(k) / static_cast<double>(std::max(1LL, n));
    const Reference ref = loop.trajectory().At(t);
    const double f = a.mass * (ref.a + Eigen::Vector3d(0, 0, a.gravity)).norm();
    if (f > need) {
      need = f;
      t_need = t;
    }
  }
  if (rep.warnings.empty() && need > t_max) {
    std::ostringstream os;
    os << "no thrust margin for the trajectory: it needs up to " << need << " N (m |a_ref + g| at t = "
       << t_need << " s), the rotors give at most " << t_max << " N";
    rep.warnings.push_back(os.str());
  }
  if (s.air_enabled) {
    // moving air acts only through the model's coefficients: a model without any (a user's
    // MJCF; every shipped one has them, models/README.md) would fly as if the air were still
    const AeroParams& ap = flown.aero_params();
    if (ap.body_drag == Eigen::Vector3d::Zero() && ap.rotor_drag == 0.0 && ap.rotor_radius == 0.0) {
      rep.warnings.push_back(
          "key 'air': the model " + s.model +
          " has no aerodynamic coefficients (quadsim_drag_body, quadsim_drag_rotor, "
          "quadsim_rotor_radius: models/README.md), so the air does not act on it");
    }
  }
  if (s.mass) {
    rep.overrides["mass"] = {{"model", BodyMass(*CachedModel(s.model))}, {"flown", BodyMass(flown)}};
  }
  if (const std::string w = StageSwitchingWarning(s); !w.empty()) rep.flight_warnings.push_back(w);
  return rep;
}

nlohmann::json MismatchJson(const PlantMismatch& mm, const Airframe& plant,
                            const Airframe& told) {
  auto params = [](const Airframe& a) {
    return nlohmann::json{{"mass", a.mass},
                          {"inertia", {a.inertia.x(), a.inertia.y(), a.inertia.z()}},
                          {"k_t", a.k_t},
                          {"k_d", a.k_d},
                          {"motor", {{"a0", a.motor.a0}, {"a1", a.motor.a1}, {"a2", a.motor.a2},
                                     {"d", a.motor.d}}}};
  };
  nlohmann::json f = {{"mass", mm.mass},
                      {"inertia", {mm.inertia.x(), mm.inertia.y(), mm.inertia.z()}},
                      {"k_t", mm.k_t},
                      {"k_d", mm.k_d},
                      {"motor", {{"a0", mm.motor_a0}, {"a1", mm.motor_a1}, {"a2", mm.motor_a2},
                                 {"d", mm.motor_d}}}};
  return {{"factors", f}, {"plant", params(plant)}, {"controller", params(told)}};
}

// The scenario's rotor faults as flown (rotor 1..4, times in s): `applied` says whether the
// flight reached the fault time, `full_at` when a loss reached its final eta.
nlohmann::json FaultsJson(const std::vector<RotorFault>& faults, double t_end) {
  nlohmann::json list = nlohmann::json::array();
  for (const RotorFault& f : faults) {
    nlohmann::json e = {{"rotor", f.rotor + 1}, {"type", RotorFaultTypeName(f.type)}, {"at", f.at}};
    if (f.type == RotorFaultType::kLoss) {
      e["eta"] = f.eta;
      e["ramp"] = f.ramp;
      e["full_at"] = f.at + f.ramp;
    }
    e["applied"] = t_end >= f.at;
    list.push_back(e);
  }
  return list;
}

// The HUD's lines for the faults active at t (one per rotor with a fault): "r1 loss 70%",
// "r2 stuck", "r3 dead".
std::vector<std::string> FaultHudLines(const RotorFaults& faults, double t) {
  std::vector<std::string> lines;
  for (int i = 0; i < 4; ++i) {
    char buf[64];
    if (faults.Dead(i, t)) {
      std::snprintf(buf, sizeof buf, "fault r%d\tdead", i + 1);
    } else if (faults.Stuck(i, t)) {
      std::snprintf(buf, sizeof buf, "fault r%d\tstuck", i + 1);
    } else if (faults.Effectiveness(i, t) < 1.0) {
      std::snprintf(buf, sizeof buf, "fault r%d\tloss, eta %.0f%%", i + 1,
                    100.0 * faults.Effectiveness(i, t));
    } else {
      continue;
    }
    lines.push_back(buf);
  }
  return lines;
}

nlohmann::json MetricsJson(const Scenario& s, const MetricsResult& mr, const RunResult& r,
                           const Airframe& plant, const Airframe& believed,
                           const AirframeReport& report, double body_mass) {
  nlohmann::json j;
  j["status"] = ToString(r.status);
  if (r.status_time >= 0) {
    j["status_time"] = r.status_time;
  } else {
    j["status_time"] = nullptr;
  }
  j["status_reason"] = mr.status_reason;
  j["t_end"] = r.t_end;
  const char* kSet[] = {"iae", "ise", "itae", "itse"};
  for (const char* set : kSet) j[set] = nlohmann::json::object();
  j["rise_time"] = nlohmann::json::object();
  j["settling_time"] = nlohmann::json::object();
  j["overshoot"] = nlohmann::json::object();
  j["overshoot_pct"] = nlohmann::json::object();
  for (int c = 0; c < kNumChannels; ++c) {
    const std::string ch = ChannelName(c);
    const ChannelMetrics& m = mr.channel[c];
    j["iae"][ch] = m.iae;
    j["ise"][ch] = m.ise;
    j["itae"][ch] = m.itae;
    j["itse"][ch] = m.itse;
    PutIfFinite(&j["rise_time"], ch, m.rise_time);
    PutIfFinite(&j["settling_time"], ch, m.settling_time);
    PutIfFinite(&j["overshoot"], ch, m.overshoot);
    PutIfFinite(&j["overshoot_pct"], ch, m.overshoot_pct);
  }
  j["chattering"] = {{"T", mr.chattering[0]},
                     {"tau_phi", mr.chattering[1]},
                     {"tau_theta", mr.chattering[2]},
                     {"tau_psi", mr.chattering[3]}};
  j["rotor"] = {
      {"peak_speed", r.peak_rotor_speed},
      {"peak_speed_per_rotor",
       {mr.peak_omega[0], mr.peak_omega[1], mr.peak_omega[2], mr.peak_omega[3]}},
      {"time_saturated",
       {mr.time_saturated[0], mr.time_saturated[1], mr.time_saturated[2], mr.time_saturated[3]}},
      {"omega_max", plant.omega_max}};
  // Rotors asked for Omega^2 < 0 or Omega > Omega_max (docs/metrics.md): per rotor and for any.
  auto time_or_null = [](double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); };
  const Eigen::Vector4d frac = mr.saturated_fraction();
  j["rotor"]["saturated_fraction"] = {frac[0], frac[1], frac[2], frac[3]};
  j["rotor"]["first_saturated"] = {time_or_null(mr.first_saturated[0]),
                                   time_or_null(mr.first_saturated[1]),
                                   time_or_null(mr.first_saturated[2]),
                                   time_or_null(mr.first_saturated[3])};
  j["rotor"]["infeasible"] = {{"time", mr.time_any_saturated},
                              {"fraction", mr.any_saturated_fraction()},
                              {"first", time_or_null(mr.first_any_saturated)}};
  j["mass"] = plant.mass;
  j["controller_mass"] = believed.mass;
  j["controller"] = s.controller;
  if (s.law) j["controller_plugin"] = {{"library", s.law->path()}, {"params", s.law_params}};
  j["actuation"] = ToString(s.actuation);
  if (!s.faults.empty()) j["faults"] = FaultsJson(s.faults, r.t_end);
  if (mr.estimation.on) {  // raw sensors and an estimator (docs/metrics.md, "Estimation")
    const MetricsResult::Estimation& e = mr.estimation;
    static const char* kAxes[] = {"x", "y", "z", "vx", "vy", "vz", "phi", "theta", "psi",
                                  "p", "q", "r"};
    nlohmann::json rms;
    for (int i = 0; i < 12; ++i) rms[kAxes[i]] = e.rms[i];
    j["estimation"] = {{"estimator", s.estimator},
                       {"rms_error", rms},
                       {"mean_nees", time_or_null(e.mean_nees)},
                       {"nees_dof", 9},
                       {"samples", e.samples},
                       {"gated", e.gated}};
  }
  j["trajectory"] = s.trajectory;
  j["wall_time"] = r.wall_time;
  j["real_time_factor"] = r.real_time_factor;
  j["setup_time"] = r.setup_time;
  j["frames"] = r.frames;
  if (!report.warnings.empty()) j["airframe_warnings"] = report.warnings;
  if (report.WarningCount() > 0) {  // every warning of the run, the airframe's first
    nlohmann::json all = nlohmann::json::array();
    for (const std::string& w : report.warnings) all.push_back(w);
    for (const std::string& w : report.flight_warnings) all.push_back(w);
    j["warnings"] = all;
  }
  if (!s.mismatch.IsNone()) j["mismatch"] = MismatchJson(s.mismatch, plant, believed);
  if (!report.overrides.empty()) j["overrides"] = report.overrides;
  nlohmann::json echo;
  try {
    std::size_t budget = kMaxExpandedNodes;
    echo = YamlToJson(YAML::Load(s.resolved_yaml), &budget);
  } catch (const YAML::Exception&) {
    echo = s.resolved_yaml;
  } catch (const EchoTooLarge&) {
    echo = s.resolved_yaml;  // the YAML text, aliases kept
  }
  // The echo says the frame body mass flown also when the model set it (no `mass` key).
  if (echo.is_object() && !echo.contains("mass")) echo["mass"] = body_mass;
  if (echo.is_null()) echo = {{"mass", body_mass}};
  j["scenario"] = {{"name", s.name},
                   {"file", s.file},
                   {"model", s.model},
                   {"gains_file", s.gains_file},
                   {"gains", s.law ? nlohmann::json::object()  // a loaded law has no gains
                                   : nlohmann::json(s.gains.ToParamMap())},
                   {"duration", s.duration},
                   {"dt", s.dt},
                   {"integrator", s.integrator},
                   {"seed", s.seed},
                   {"yaml", echo}};
  return j;
}

// Video recording: a session of the video module (loaded on first use), a frame every 1/fps of
// simulated time.
class Recorder {
 public:
  Recorder(const Scenario& s, const QuadModel& quad, const FlightLoop& loop,
           const Disturbance* wind, const RunOptions& o)
      : s_(s), wind_(wind), faults_(s.faults) {
    if (s.air_enabled) air_ = s.air.Make(nullptr);
    total_ = static_cast<int>(std::floor(s.duration * s.video.fps + 1e-9));
    VideoSessionConfig c;
    c.width = s.video.width;
    c.height = s.video.height;
    c.camera = s.video.camera;
    c.fps = s.video.fps;
    c.crf = s.video.crf;
    c.video_path = o.video_path;
    c.last_frame_path = o.last_frame_path;
    const int n = 600;
    for (int i = 0; i <= n; ++i) c.desired_W.push_back(loop.trajectory().At(s.duration * i / n).p);
    session_ = OpenVideoSession(quad.model(), c);
  }

  // Renders a frame when simulated time t has reached the next frame time.
  void MaybeFrame(double t, mjData* d, const FlightSample& sample) {
    if (frames_ >= total_) return;
    if (t + 1e-9 < static_cast<double>(frames_) / s_.video.fps) return;
    std::vector<std::string> left, right;
    char buf[160];
    std::snprintf(buf, sizeof buf, "time\t%.2f s", t);
    left.push_back(buf);
    std::snprintf(buf, sizeof buf, "mass\t%.2f kg", mass_);
    left.push_back(buf);
    left.push_back("controller\t" + s_.controller + " (" + ToString(s_.actuation) + ")");
    if (wind_) {
      const Eigen::Vector3d a = wind_->Accel_W(t, sample.x.p_W);
      std::snprintf(buf, sizeof buf, "wind\t%.2f %.2f %.2f m/s2", a.x(), a.y(), a.z());
      left.push_back(buf);
    } else if (!air_) {
      left.push_back("wind\tnone");
    }
    if (air_) {  // moving air (the scenario's `air`): its velocity at the vehicle
      const Eigen::Vector3d v = air_->Velocity_W(t, sample.x.p_W);
      std::snprintf(buf, sizeof buf, "air\t%.1f %.1f %.1f m/s", v.x(), v.y(), v.z());
      left.push_back(buf);
    }
    std::snprintf(buf, sizeof buf, "|e_p|\t%.3f m", (sample.x.p_W - sample.log.ref.p).norm());
    left.push_back(buf);
    if (sample.estimated) {  // the estimator's position error, and its 3 sigma bound
      const double sigma = sample.estimate.sigma.head<3>().norm();
      std::snprintf(buf, sizeof buf, "est err\t%.1f mm, 3 sigma %.1f",
                    1e3 * (sample.measured.p_W - sample.x.p_W).norm(), 3e3 * sigma);
      left.push_back(buf);
    }
    for (const std::string& line : FaultHudLines(faults_, t)) left.push_back(line);
    for (int i = 0; i < 4; ++i) {
      std::snprintf(buf, sizeof buf, "w%d\t%.0f rad/s", i + 1, sample.omega[i]);
      right.push_back(buf);
    }
    try {
      session_->Frame(d, sample.x.p_W, left, right);
    } catch (const std::exception& e) {
      throw OutputError(e.what());  // the video cannot be made: an output's failure
    }
    ++frames_;
  }

  // Closes the file and writes the last frame. A flight that stopped early (diverged, crashed)
  // gives a shorter video: it ends where the flight ended.
  void Finish() {
    try {
      session_->Finish();
    } catch (const std::exception& e) {
      throw OutputError(e.what());
    }
  }

  void set_mass(double m) { mass_ = m; }
  int frames() const { return frames_; }
  int total() const { return total_; }

 private:
  const Scenario& s_;
  std::unique_ptr<AirField> air_;  // the same field as the plant's (same seed: same table)
  const Disturbance* wind_;
  RotorFaults faults_;  // the scenario's, for the HUD's fault lines
  std::unique_ptr<VideoSession> session_;
  int frames_ = 0, total_ = 0;
  double mass_ = 0.0;
};

// Adapts a lambda to FlightObserver.
template <typename Fn>
class LambdaObserver : public FlightObserver {
 public:
  explicit LambdaObserver(Fn fn) : fn_(std::move(fn)) {}
  void OnSample(const FlightSample& sample, long long k, bool last) override {
    fn_(sample, k, last);
  }

 private:
  Fn fn_;
};
template <typename Fn>
LambdaObserver<Fn> RunObserver(Fn fn) {
  return LambdaObserver<Fn>(std::move(fn));
}

}  // namespace

int TimeSeries::Index(const std::string& name) const {
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i] == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<double> TimeSeries::Column(const std::string& name) const {
  std::vector<double> out;
  const int c = Index(name);
  if (c < 0) return out;
  out.reserve(rows());
  for (std::size_t r = 0; r < rows(); ++r) out.push_back(At(r, c));
  return out;
}

std::vector<std::string> TimeSeriesGroups(const Scenario& s) {
  std::vector<std::string> groups;  // OptionalColumnGroups() names, one line per feature
  // with a rig the measured state is the estimator's (what the law read)
  if (!s.sensors.Perfect() || !s.rig.empty()) groups.push_back("measured");
  if (!s.rig.empty()) groups.push_back("estimate");
  if (s.battery) groups.push_back("battery");
  return groups;
}

namespace {

// The scenario's battery against the model's motor (its current needs a1, d, J_r > 0).
void CheckBattery(const Scenario& s, const Airframe& airframe) {
  if (!s.battery) return;
  try {
    Battery check(*s.battery, airframe);
  } catch (const std::invalid_argument& e) {
    throw ScenarioError(Where(s, "battery") + e.what() + " (model " + s.model + ")");
  }
}

}  // namespace

std::unique_ptr<StateSensor> MakeSensor(const Scenario& s) {
  std::string error;
  if (!s.rig.empty()) {  // raw sensors and an estimator (controller/estimation/estimator.h)
    RawSensorConfig raw;
    RawRig(s.rig, &raw);
    raw.seed = s.sensors.seed;
    // the reader admits only truth (no rig), complementary and ekf
    const EstimatorKind kind =
        s.estimator == "ekf" ? EstimatorKind::kEkf : EstimatorKind::kComplementary;
    std::unique_ptr<EstimatedStateSensor> sensor =
        EstimatedStateSensor::Create(raw, kind, s.dt, &error);
    if (!sensor) throw ScenarioError(Where(s, "sensors") + error);
    return sensor;
  }
  if (s.sensors.Perfect()) return nullptr;
  std::unique_ptr<MeasuredStateSensor> sensor =
      MeasuredStateSensor::Create(s.sensors, s.dt, &error);
  if (!sensor) throw ScenarioError(Where(s, "sensors") + error);
  return sensor;
}

void ValidateScenario(const Scenario& s) { ValidateScenarios({&s}, 1); }

namespace {

// What the model stage of a scenario depends on (BuildModel can refuse only by these).
std::string ModelKey(const Scenario& s) {
  std::ostringstream os;
  os.precision(17);
  const PlantMismatch& m = s.mismatch;
  os << (s.mass ? *s.mass : -1.0) << ' ' << static_cast<int>(s.actuation) << ' ' << m.mass << ' '
     << m.inertia.x() << ' ' << m.inertia.y() << ' ' << m.inertia.z() << ' ' << m.k_t << ' '
     << m.k_d << ' ' << m.motor_a0 << ' ' << m.motor_a1 << ' ' << m.motor_a2 << ' ' << m.motor_d
     << ' ' << s.model;
  return os.str();
}

}  // namespace

std::size_t ValidateScenarios(const std::vector<const Scenario*>& scenarios, int threads,
                              const std::function<void(int, const ScenarioError&)>& on_error) {
  // The model stage (a 10 MB MuJoCo copy, ~3 ms) once per distinct model, first-seen order.
  std::map<std::string, int> group_of;
  std::vector<int> group(scenarios.size()), first;
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const auto [it, fresh] = group_of.emplace(ModelKey(*scenarios[i]), first.size());
    if (fresh) first.push_back(static_cast<int>(i));
    group[i] = it->second;
  }
  struct ModelCheck {
    std::optional<ModelRefused> refused;
    Airframe nominal, flown;  // what the controller is told, the true vehicle
  };
  std::vector<ModelCheck> checks(first.size());
  ParallelFor(static_cast<int>(first.size()), threads, [&](int g) {
    try {
      std::unique_ptr<QuadModel> quad = BuildModel(*scenarios[first[g]], false, &checks[g].nominal);
      checks[g].flown = quad->airframe();
    } catch (const ModelRefused& r) {
      checks[g].refused = r;
    }
  });
  // Then every scenario on its own (cheap): the error reported is the first in the given order,
  // on any thread count (ParallelFor rethrows the lowest index's).
  ParallelFor(static_cast<int>(scenarios.size()), threads, [&](int i) {
    const Scenario& s = *scenarios[i];
    try {
      const ModelCheck& c = checks[group[i]];
      if (c.refused) throw ScenarioError(Where(s, c.refused->key) + c.refused->what);
      CheckBattery(s, c.flown);  // the true vehicle's motor feeds the pack
      std::unique_ptr<FlightLoop> loop = MakeFlightLoop(s, c.nominal);
      std::unique_ptr<Disturbance> wind = MakeWind(s);
      std::unique_ptr<AirField> air = MakeAir(s);
    } catch (const ScenarioError& e) {
      if (on_error) on_error(i, e);  // may throw its own error instead
      throw;
    }
  });
  return first.size();
}

std::string StageSwitchingWarning(const Scenario& s) {
  if (s.control_rate != 0.0 || s.law || s.make_controller || s.integrator != "rk4") return "";
  if (s.gains.law() == ControlLaw::kBsc) return "";  // no switching term
  std::string loops;
  for (int c = 0; c < static_cast<int>(s.gains.switching.size()); ++c) {
    if (s.gains.switching[c].type != SwitchingType::kSign) continue;
    loops += (loops.empty() ? "" : ", ") + std::string(ChannelSuffix(c));
  }
  if (loops.empty()) return "";
  return "control_rate: stage with sign() in the " + loops +
         " loop(s) on RK4: the law switches between the integrator's stages, which biases the "
         "logged body rates p, q, r (the set point's level hover, still to 1e-12 rad, logs "
         "p = -0.016 rad/s at dt = 1 ms, first order in dt; docs/control.md, \"Stage timing and "
         "sign()\"); control_rate: 1000 or sat/tanh switching avoids it";
}

std::vector<std::string> AirframeReport::Lines() const {
  std::vector<std::string> lines;
  for (const std::string& w : warnings) lines.push_back("warning: " + w);
  for (const std::string& w : flight_warnings) lines.push_back("warning: " + w);
  for (const std::string& n : OverrideNotes()) lines.push_back(n);
  return lines;
}

std::vector<std::string> AirframeReport::OverrideNotes() const {
  std::vector<std::string> notes;
  for (const auto& [key, v] : overrides.items()) {
    std::ostringstream os;
    os << "the scenario overrides the model's " << key << ": " << v["model"].dump()
       << " in the model, " << v["flown"].dump() << " flown";
    notes.push_back(os.str());
  }
  return notes;
}

AirframeReport CheckAirframe(const Scenario& s) {
  Airframe nominal;
  std::unique_ptr<QuadModel> quad = MakeModel(s, /*headless=*/true, &nominal);
  std::unique_ptr<FlightLoop> loop = MakeFlightLoop(s, nominal);
  return MakeAirframeReport(s, *quad, *loop);
}

RunResult RunScenario(const Scenario& s, const RunOptions& o) {
  const auto wall0 = std::chrono::steady_clock::now();
  auto wall = [&] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  };
  // Bad input throws ScenarioError from here, before anything runs.
  const bool video = !o.video_path.empty() && s.video.enabled;
  Airframe nominal;  // what the controller is told (the true vehicle differs by `mismatch`)
  std::unique_ptr<QuadModel> quad = MakeModel(s, /*headless=*/!video, &nominal);
  std::unique_ptr<FlightLoop> loop = MakeFlightLoop(s, nominal);
  std::unique_ptr<Disturbance> wind = MakeWind(s);
  std::unique_ptr<AirField> air = MakeAir(s);
  std::unique_ptr<Aerodynamics> aero;
  if (air) aero = std::make_unique<Aerodynamics>(quad->aero_params(), air.get());
  const RotorFaults faults(s.faults);  // checked by the scenario reader

  CheckBattery(s, quad->airframe());

  RunResult r;
  const std::vector<Column> columns = TimeSeriesColumns(TimeSeriesGroups(s));
  for (const Column& c : columns) r.timeseries.columns.emplace_back(c.name);
  TakeMujocoWarnings();  // this run's warnings only (they are per thread)
  try {
    MujocoPlant plant(quad.get(), wind.get(), aero.get(), &faults,
                      s.battery ? &*s.battery : nullptr);
    FlightSpec spec;
    spec.duration = s.duration;
    spec.dt = s.dt;
    spec.x0.p_W = s.initial.position;
    spec.x0.euler = s.initial.euler;
    spec.omega0 = s.initial.rotor_speeds
                      ? *s.initial.rotor_speeds
                      : Eigen::Vector4d::Constant(quad->airframe().HoverSpeed());
    spec.control_rate = s.control_rate;
    spec.control_delay = s.control_delay;
    std::unique_ptr<StateSensor> sensor = MakeSensor(s);
    spec.sensor = sensor.get();
    spec.cancel = o.cancel;

    std::unique_ptr<Recorder> recorder;
    if (video) {
      recorder = std::make_unique<Recorder>(s, *quad, *loop, wind.get(), o);
      recorder->set_mass(quad->airframe().mass);
    }
    const long long n_steps = std::llround(s.duration / s.dt);
    // Rows every log_stride steps (log.rate), plus the last one; metrics use every step.
    const long long log_stride =
        std::max<long long>(1, std::llround(1.0 / (s.log_rate * s.dt)));
    if (o.keep_timeseries) {
      r.timeseries.data.reserve((n_steps / log_stride + 2) * columns.size());
      AdviseHugePages(r.timeseries.data.data(), r.timeseries.data.capacity() * sizeof(double));
    }
    const bool log = o.keep_timeseries || o.rows != nullptr;
    std::vector<double> row;  // one row for the sink (reused: no allocation per row)
    row.reserve(columns.size());
    const long long progress_every = std::max<long long>(1, n_steps / 100);
    auto observer = RunObserver([&](const FlightSample& sample, long long k, bool last) {
      if (recorder && sample.x.AllFinite()) recorder->MaybeFrame(sample.t, plant.data(), sample);
      if (log && (k % log_stride == 0 || last)) {
        const Eigen::Vector3d wind_a =
            wind ? wind->Accel_W(sample.t, sample.x.p_W) : Eigen::Vector3d::Zero();
        // the supply at this sample's step start; after the last step (k = N) the charge left
        // with that step's voltage and current (no step follows to solve a new supply)
        SupplyPoint supply;
        if (const Battery* b = plant.battery(); b != nullptr) {
          supply = b->step_start();
          if (k == n_steps) supply.soc = b->soc();
        }
        if (o.rows != nullptr) {
          row.clear();
          AppendRow({sample, wind_a, supply}, columns, &row);
          o.rows->Row(row.data(), row.size());
          if (o.keep_timeseries) {
            r.timeseries.data.insert(r.timeseries.data.end(), row.begin(), row.end());
          }
        } else {
          AppendRow({sample, wind_a, supply}, columns, &r.timeseries.data);
        }
      }
      if (o.observer != nullptr) o.observer->OnSample(sample, k, last);
      if (o.progress && !last && k % progress_every == 0) {
        Progress p{sample.t, s.duration, recorder ? recorder->frames() : 0,
                   recorder ? recorder->total() : 0, wall()};
        o.progress(p);
      }
    });

    r.setup_time = wall();  // model clone, mjData, controller, recorder: before the first step
    const FlightOutcome flight = Fly(&plant, loop.get(), spec, {&observer});
    if (recorder) {
      recorder->Finish();
      r.frames = recorder->frames();
    }
    const MetricsResult& mr = flight.metrics;
    r.t_end = flight.t_end;
    r.status = mr.status;
    r.status_time = std::isfinite(mr.status_time) ? mr.status_time : -1.0;
    r.flight = mr;
    for (int c = 0; c < kNumChannels; ++c) {
      r.iae[c] = mr.channel[c].iae;
      r.ise[c] = mr.channel[c].ise;
      r.itae[c] = mr.channel[c].itae;
      r.itse[c] = mr.channel[c].itse;
    }
    r.peak_rotor_speed = mr.peak_omega.maxCoeff();
    r.wall_time = wall();
    const double flight_wall = r.wall_time - r.setup_time;
    r.real_time_factor = flight_wall > 0 ? r.t_end / flight_wall : 0.0;
    Airframe believed = nominal;
    if (s.controller_mass) believed.mass = *s.controller_mass;
    r.metrics = MetricsJson(s, mr, r, quad->airframe(), believed,
                            MakeAirframeReport(s, *quad, *loop), BodyMass(*quad));
    if (o.progress) {
      Progress p{r.t_end, s.duration, r.frames, recorder ? recorder->total() : 0, r.wall_time};
      o.progress(p);
    }
  } catch (const OutputError& e) {
    r.status = FlightStatus::kError;
    r.error = e.what();
    r.output_error = true;
  } catch (const std::exception& e) {
    r.status = FlightStatus::kError;
    r.error = e.what();
  }
  r.warnings = TakeMujocoWarnings();
  return r;
}

ScenarioPlant::ScenarioPlant() = default;
ScenarioPlant::~ScenarioPlant() = default;

std::unique_ptr<ScenarioPlant> MakeScenarioPlant(const Scenario& s) {
  auto out = std::make_unique<ScenarioPlant>();
  out->quad = MakeModel(s, /*headless=*/true, &out->nominal);
  out->wind = MakeWind(s);
  CheckBattery(s, out->quad->airframe());
  out->faults = std::make_unique<RotorFaults>(s.faults);
  out->plant = std::make_unique<MujocoPlant>(out->quad.get(), out->wind.get(), nullptr,
                                             out->faults.get(), s.battery ? &*s.battery : nullptr);
  out->x0.p_W = s.initial.position;
  out->x0.euler = s.initial.euler;
  out->omega0 = s.initial.rotor_speeds
                    ? *s.initial.rotor_speeds
                    : Eigen::Vector4d::Constant(out->quad->airframe().HoverSpeed());
  return out;
}

std::unique_ptr<FlightLoop> MakeFlightLoop(const Scenario& s, const Airframe& plant) {
  FlightLoopConfig config;
  ControlLaw law;
  config.law = s.law;  // a loaded law (controller/abi/) when set, else the gains' law
  config.law_params = s.law_params;
  config.make_controller = s.make_controller;  // a law built in code (the Python bindings)
  if (!s.law && !s.make_controller &&
      (!ParseControlLaw(s.controller, &law) || law != s.gains.law())) {
    throw ScenarioError(Where(s, "controller") + "'" + s.controller +
                        "' does not match the law of its gains (" + ToString(s.gains.law()) + ")");
  }
  config.gains = s.gains;
  config.trajectory = s.trajectory;
  config.trajectory_params = s.trajectory_params;
  config.airframe = plant;
  if (s.controller_mass) config.airframe.mass = *s.controller_mass;
  config.actuation.mode = s.actuation;
  std::string error;
  std::unique_ptr<FlightLoop> loop = FlightLoop::Create(config, &error);
  if (!loop) throw ScenarioError(Where(s, "controller") + error);
  if (s.law) {
    // A loaded law is asked once, at the initial state, before anything flies: a library that
    // cannot give a finite command there is refused as bad input; later it ends the flight
    // (status diverged, the reason naming the library and the symbol).
    State x0;
    x0.p_W = s.initial.position;
    x0.euler = s.initial.euler;
    const Eigen::Vector4d omega0 = s.initial.rotor_speeds
                                       ? *s.initial.rotor_speeds
                                       : Eigen::Vector4d::Constant(plant.HoverSpeed());
    loop->Reset();
    loop->CommitStep(0.0, x0, omega0);
    loop->Compute(0.0, x0, omega0, nullptr);
    if (loop->controller().Fault(&error)) {
      throw ScenarioError(Where(s, "controller.plugin") + error);
    }
    loop->Reset();
  }
  return loop;
}

}  // namespace quadsim
