#include "controller/sim/flight.h"

#include <cmath>
#include <deque>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace quadsim {
namespace {

// Per rotor 1 when the square s_i asks for Omega^2 < 0 or Omega > Omega_max (s_max =
// Omega_max^2), else 0; and whether any does.
Eigen::Vector4d SaturationFlags(const Eigen::Vector4d& squares, double s_max, double* any) {
  Eigen::Vector4d f;
  for (int i = 0; i < 4; ++i) f[i] = (squares[i] > s_max || squares[i] < 0.0) ? 1.0 : 0.0;
  *any = f.maxCoeff();
  return f;
}

// The stage-weighted mean sum_s b_s v_s of what the stages of one step commanded: the step's
// effective command (its mean over the step's time, as the integrator applies it).
struct StageMean {
  const std::vector<double>* weights = nullptr;
  int stage = 0;
  double used = 0.0;  // sum of the weights of the stages seen
  double thrust = 0.0;
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();
  Eigen::Vector4d squares = Eigen::Vector4d::Zero(), feasible = Eigen::Vector4d::Zero();
  Eigen::Vector4d u = Eigen::Vector4d::Zero(), positive = Eigen::Vector4d::Zero();
  Eigen::Vector4d saturated = Eigen::Vector4d::Zero();
  double saturated_any = 0.0;
  bool valid = true;

  void Begin(const std::vector<double>* w) { *this = StageMean{w}; }
  // The weight of the next stage (0 for a call beyond the integrator's declared stages).
  double Next() {
    const double w = stage < static_cast<int>(weights->size()) ? (*weights)[stage] : 0.0;
    ++stage;
    used += w;
    return w;
  }
  void AddCommand(double w, const ActuatorCommand& cmd) {
    u += w * cmd.u;
    for (int i = 0; i < 4; ++i) positive[i] += w * (cmd.u[i] > 0.0 ? cmd.u[i] : 0.0);
  }
  void AddLaw(double w, const FlightLog& log, double s_max) {
    thrust += w * log.thrust;
    torque += w * log.torque;
    squares += w * log.squares;
    feasible += w * log.omega_des.cwiseAbs2();
    // the weighted SaturationFlags without the multiplications (a hot path: every stage): w * 1
    // is w and x + w * 0 is x exactly (the sums start at +0, w >= 0), so only a flagged rotor's
    // sum changes, by w, bit for bit as sum_s w_s f_s
    bool any = false;
    for (int i = 0; i < 4; ++i) {
      if (log.squares[i] > s_max || log.squares[i] < 0.0) {
        saturated[i] += w;
        any = true;
      }
    }
    if (any) saturated_any += w;
    valid = valid && log.valid;
  }
  // Rescales when the plant called fewer (or more) stages than its weights declare.
  double Scale() const { return stage == static_cast<int>(weights->size()) ? 1.0 : 1.0 / used; }
};

// control_rate = stage: the loop at every integrator stage on the stage's state. The first
// stage's log gives the sample's reference, desired angles and sliding variables; its command
// columns become the stage-weighted means (StageMean).
class LoopStages : public StageControl {
 public:
  LoopStages(const FlightLoop* loop, const std::vector<double>* weights, double s_max)
      : loop_(loop), weights_(weights), s_max_(s_max) {}

  void Begin(FlightLog* log) {
    log_ = log;
    mean_.Begin(weights_);
  }
  int stages() const { return mean_.stage; }

  ActuatorCommand AtStage(double t, const State& x, const Eigen::Vector4d& omega) override {
    FlightLog* log = mean_.stage == 0 ? log_ : &scratch_;
    const ActuatorCommand cmd = loop_->Compute(t, x, omega, log);
    const double w = mean_.Next();
    mean_.AddCommand(w, cmd);
    mean_.AddLaw(w, *log, s_max_);
    return cmd;
  }

  // The step's effective command into the sample: the log's T, tau, squares, Omega_des
  // (sqrt of the mean Omega_des^2), u and valid (every stage valid), the saturation fractions;
  // *positive: the mean of max(u_i, 0) (the ideal rotor speeds' squares).
  void Finish(FlightSample* sample, Eigen::Vector4d* positive) const {
    const double c = mean_.Scale();
    FlightLog& log = *log_;
    log.thrust = c * mean_.thrust;
    log.torque = c * mean_.torque;
    log.squares = c * mean_.squares;
    log.omega_des = (c * mean_.feasible).cwiseSqrt();
    log.u = c * mean_.u;
    log.valid = mean_.valid;
    // fractions of the weight seen: exactly 1 when every stage asked so
    sample->saturated = mean_.saturated / mean_.used;
    sample->saturated_any = mean_.saturated_any / mean_.used;
    *positive = c * mean_.positive;
  }

 private:
  const FlightLoop* loop_;
  const std::vector<double>* weights_;
  double s_max_;
  FlightLog* log_ = nullptr;
  FlightLog scratch_;
  StageMean mean_;
};

// A sampled controller: the held evaluation at every stage, through the actuator (ideal: the
// held squares, constant; bldc: the ESC's speed loop from the stage's rotor speeds, whose
// stage-weighted mean is the step's effective voltage).
class HeldStages : public StageControl {
 public:
  HeldStages(const FlightLoop* loop, const std::vector<double>* weights)
      : loop_(loop), weights_(weights) {}

  void Begin(const FlightLog* held) {
    held_ = held;
    mean_.Begin(weights_);
  }
  int stages() const { return mean_.stage; }
  // The step's effective command: the first stage's when constant over the step (ideal: exact),
  // else the stage-weighted mean.
  Eigen::Vector4d Effective() const {
    return varies_ ? Eigen::Vector4d(mean_.Scale() * mean_.u) : first_.u;
  }

  ActuatorCommand AtStage(double, const State&, const Eigen::Vector4d& omega) override {
    const ActuatorCommand cmd = loop_->Actuate(*held_, omega);
    if (mean_.stage == 0) {
      first_ = cmd;
      varies_ = false;
    } else if (cmd.u != first_.u) {
      varies_ = true;
    }
    mean_.AddCommand(mean_.Next(), cmd);
    return cmd;
  }

 private:
  const FlightLoop* loop_;
  const std::vector<double>* weights_;
  const FlightLog* held_ = nullptr;
  StageMean mean_;
  ActuatorCommand first_;
  bool varies_ = false;
};

// The time of sample k as logged: k dt rounded to dt's decimal resolution, the double nearest
// the decimal k dt when dt has at most 9 significant decimals (dt = 5e-3: k 5 / 1000, an exact
// numerator, so sample 9999 is 49.995 where 9999 * 0.005 gives 49.995000000000005); else k dt.
// The flight itself keeps t_k = k * dt (no drift, and a changed time would move every
// sign()-switching flight's outputs): the two differ by at most a rounding of t.
class SampleClock {
 public:
  explicit SampleClock(double dt) : dt_(dt) {
    double scale = 1.0;
    for (int n = 0; n <= 15; ++n, scale *= 10.0) {
      const double m = std::round(dt * scale);
      if (m >= 1.0 && m <= 1e9 && std::abs(dt * scale - m) <= 1e-6) {
        num_ = m;
        den_ = scale;
        return;
      }
    }
  }
  double At(long long k) const {
    const double n = static_cast<double>(k) * num_;  // exact below 2^53
    return den_ > 0.0 && n < 9007199254740992.0 ? n / den_ : static_cast<double>(k) * dt_;
  }

 private:
  double dt_, num_ = 0.0, den_ = 0.0;
};

std::string Seconds(double v) {
  std::ostringstream os;
  os.precision(10);
  os << v << " s";
  return os.str();
}

}  // namespace

std::string CheckControlTiming(double rate, double delay, double dt, long long* period_steps,
                               long long* delay_steps) {
  if (period_steps != nullptr) *period_steps = 0;
  if (delay_steps != nullptr) *delay_steps = 0;
  if (!(rate >= 0.0) || !std::isfinite(rate)) {
    return "control_rate: must be 'stage' or a rate in Hz > 0";
  }
  if (!(delay >= 0.0) || !std::isfinite(delay)) return "control_delay: must be >= 0 s";
  if (!(dt > 0.0) || !std::isfinite(dt)) return "dt: must be > 0 s";
  if (rate == 0.0) {
    if (delay != 0.0) {
      return "control_delay: needs a control_rate (with 'stage' the law runs at every "
             "integrator stage: there is no sample to delay)";
    }
    return "";
  }
  const double steps = 1.0 / (rate * dt);
  const long long p = steps < 1e12 ? std::llround(steps) : 0;
  if (p < 1 || std::abs(steps - static_cast<double>(p)) > 1e-9 * steps) {
    std::ostringstream os;
    os.precision(10);
    os << "control_rate: its period 1/" << rate << " Hz = " << Seconds(1.0 / rate)
       << " is not a whole number of steps of dt = " << Seconds(dt) << " (" << steps
       << " steps); use 1/(n dt) for a whole n >= 1, e.g. " << 1.0 / (std::max(1.0, std::round(steps)) * dt)
       << " Hz";
    return os.str();
  }
  const double ls = delay / dt;
  const long long l = ls < 1e12 ? std::llround(ls) : -1;
  if (l < 0 || std::abs(ls - static_cast<double>(l)) > 1e-9 * std::max(1.0, ls)) {
    std::ostringstream os;
    os.precision(10);
    os << "control_delay: " << Seconds(delay) << " is not a whole number of steps of dt = "
       << Seconds(dt) << " (" << ls << " steps)";
    return os.str();
  }
  if (period_steps != nullptr) *period_steps = p;
  if (delay_steps != nullptr) *delay_steps = l;
  return "";
}

FlightOutcome Fly(Plant* plant, FlightLoop* loop, const FlightSpec& spec,
                  std::initializer_list<FlightObserver*> observers) {
  long long period = 0, delay = 0;
  if (const std::string e =
          CheckControlTiming(spec.control_rate, spec.control_delay, spec.dt, &period, &delay);
      !e.empty()) {
    throw std::invalid_argument("FlightSpec: " + e);
  }
  const bool sampled = period > 0;
  if (spec.sensor != nullptr && !sampled) {
    throw std::invalid_argument(
        "FlightSpec: a sensor needs a control_rate (with 'stage' the law reads the true state "
        "at every integrator stage)");
  }
  MetricsConfig mc = spec.metrics;
  mc.omega_max = plant->airframe().omega_max;
  MetricsAccumulator metrics(mc);
  plant->Reset(spec.x0, spec.omega0);
  loop->Reset();
  if (spec.sensor != nullptr) spec.sensor->Reset();
  const double s_max = plant->airframe().omega_max * plant->airframe().omega_max;
  const std::vector<double>* weights = &plant->stage_weights();
  LoopStages stages(loop, weights, s_max);
  HeldStages held(loop, weights);
  // A sampled controller's applied evaluation (initially: the rotors kept at their initial
  // speeds) and the evaluations still in flight under a delay (step from which each applies).
  FlightLog applied;
  if (sampled) applied = loop->InitialLog(0.0, spec.omega0);
  std::deque<std::pair<long long, FlightLog>> pending;
  const bool ideal = plant->airframe().mode == ActuationMode::kIdeal;
  const long long n_steps = std::llround(spec.duration / spec.dt);

  FlightOutcome out;
  FlightStatus plant_status = FlightStatus::kOk;
  double plant_time = NAN;
  std::string plant_reason;
  FlightSample sample;
  const SampleClock clock(spec.dt);
  // the controller's output: invalid at every sample since (NaN: valid at the last sample), and
  // whether it ever was valid
  double invalid_since = NAN;
  bool ever_valid = false;
  for (long long k = 0; k <= n_steps; ++k) {
    const double t = static_cast<double>(k) * spec.dt;  // no drift from repeated addition
    // The final sample (k = N > 0) closes step N - 1 and holds its command: `sample` still has
    // that step's command columns, saturation and (ideal) effective rotor speeds; only the
    // state, the time, the reference and the law's state-dependent columns are new.
    const bool closing = k == n_steps && n_steps > 0;
    const Eigen::Vector4d closed_omega = sample.omega;
    sample.t = clock.At(k);
    sample.x = plant->state();
    sample.omega = plant->rotor_speeds();
    sample.measured =
        spec.sensor != nullptr ? spec.sensor->Measure(k, t, sample.x) : sample.x;
    sample.estimated = spec.sensor != nullptr && spec.sensor->Report(&sample.estimate);
    if (sampled && closing) {
      // no step follows: no sample instant, nothing applies; the held evaluation of step N - 1
      sample.log.t = t;
      sample.log.ref = loop->trajectory().At(t);
    } else if (sampled) {
      if (k % period == 0) {  // a sample instant: the law once, on what the controller reads
        if (k < n_steps) loop->CommitStep(t, sample.measured, sample.omega);
        FlightLog eval;
        loop->Compute(t, sample.measured, sample.omega, &eval);
        if (delay == 0) {
          applied = std::move(eval);
        } else {
          pending.emplace_back(k + delay, std::move(eval));
        }
      }
      while (!pending.empty() && pending.front().first <= k) {
        applied = std::move(pending.front().second);
        pending.pop_front();
      }
      sample.log = applied;
      sample.log.t = t;
      sample.log.ref = loop->trajectory().At(t);
    }
    // the mean of max(u_i, 0) over the step: the ideal rotor speeds' squares
    Eigen::Vector4d positive;
    bool have_positive = false;
    if (k < n_steps) {
      int n_stages = 0;
      if (sampled) {
        held.Begin(&applied);
        plant->Step(t, spec.dt, &held);
        n_stages = held.stages();
        if (n_stages > 0) sample.log.u = held.Effective();
      } else {
        loop->CommitStep(t, sample.x, sample.omega);
        stages.Begin(&sample.log);
        plant->Step(t, spec.dt, &stages);
        n_stages = stages.stages();
        if (n_stages > 0) {
          stages.Finish(&sample, &positive);
          have_positive = true;
        }
      }
      if (n_stages == 0) throw std::runtime_error("the plant never called the controller");
      ++out.steps;
      if (plant_status == FlightStatus::kOk && loop->controller().Fault(&plant_reason)) {
        plant_status = FlightStatus::kDiverged;  // a loaded law's command: a result, no crash
        plant_time = sample.t;
      }
    } else if (closing && !sampled) {
      // the evaluation at the row's state for its reference, desired angles and sliding
      // variables (as every row's first stage); the command columns stay step N - 1's
      FlightLog at_end;
      loop->Compute(t, sample.x, sample.omega, &at_end);
      sample.log.t = at_end.t;
      sample.log.ref = at_end.ref;
      sample.log.euler_des = at_end.euler_des;
      sample.log.sliding = at_end.sliding;
      sample.log.sliding_att = at_end.sliding_att;
    } else if (!closing) {  // a flight of no step (N = 0): its one evaluation
      loop->Compute(t, sample.x, sample.omega, &sample.log);
    }
    if ((sampled && !closing) || n_steps == 0) {  // one evaluation for the whole step
      sample.saturated = SaturationFlags(sample.log.squares, s_max, &sample.saturated_any);
    }
    if (ideal && closing) {
      sample.omega = closed_omega;  // step N - 1's effective rotor speeds
    } else if (ideal) {
      if (!have_positive) {
        for (int i = 0; i < 4; ++i) positive[i] = sample.log.u[i] > 0.0 ? sample.log.u[i] : 0.0;
      }
      sample.omega = positive.cwiseSqrt();
    }
    metrics.Add(sample);
    if (sample.log.valid) {
      invalid_since = NAN;
      ever_valid = true;
    } else if (std::isnan(invalid_since)) {
      invalid_since = sample.t;
    }
    if (plant_status == FlightStatus::kOk) {
      if (plant->Unstable(&plant_reason)) {
        plant_status = FlightStatus::kDiverged;
        plant_time = sample.t;
      } else if (plant->battery() != nullptr && plant->battery()->Depleted(&plant_reason)) {
        plant_status = FlightStatus::kBatteryDepleted;  // the supply at t, below its cutoff
        plant_time = sample.t;
      } else if (const bool invalid_too_long =
                     !std::isnan(invalid_since) &&
                     sample.t - invalid_since >= mc.invalid_time - 0.5 * spec.dt;
                 invalid_too_long || (k == n_steps && !ever_valid)) {
        // no law is flying it: the command is the controller's fallback (docs/control.md)
        plant_status = FlightStatus::kDiverged;
        plant_time = sample.t;
        std::ostringstream os;
        os.precision(10);
        if (invalid_too_long) {
          os << "the controller's output was invalid at every sample for " << mc.invalid_time
             << " s (since t = " << invalid_since << " s)";
        } else {
          os << "the controller's output was never valid";
        }
        plant_reason = os.str();
      } else if (sample.x.p_W.z() < -mc.lift_off_height &&
                 metrics.status() == FlightStatus::kOk) {
        plant_status = FlightStatus::kCrashed;
        plant_time = sample.t;
        plant_reason = "sank below the ground (Z < -0.05 m) without lifting off";
      }
    }
    const bool stop = plant_status != FlightStatus::kOk ||
                      metrics.status() != FlightStatus::kOk ||
                      (spec.cancel != nullptr && spec.cancel->load());
    const bool last = stop || k == n_steps;
    out.t_end = sample.t;
    for (FlightObserver* o : observers) o->OnSample(sample, k, last);
    if (last) break;
  }
  out.metrics = metrics.Finish();
  if (out.metrics.status == FlightStatus::kOk && plant_status != FlightStatus::kOk) {
    out.metrics.status = plant_status;
    out.metrics.status_time = plant_time;
    out.metrics.status_reason = plant_reason;
  }
  return out;
}

}  // namespace quadsim
