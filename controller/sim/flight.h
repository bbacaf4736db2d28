// The one closed-loop flight engine: every flight quadsim flies (quadsim run, sweeps, tuning,
// comparisons, benchmarks, tests), on either plant, goes through Fly.
//
// Timing (the contract of controller/control/flight_loop.h), for k = 0 .. N, N = round(D / dt):
//   t_k = k * dt; x_k, omega_k = plant state at the start of step k; m_k = what the controller
//   reads at t_k (spec.sensor->Measure(k, t_k, x_k), or x_k without a sensor)
//   control_rate = 0 ("stage", the thesis setting): k < N: loop.CommitStep(t_k, x_k, omega_k);
//          plant.Step(t_k, dt) with loop.Compute at every integrator stage on the stage's (true)
//          state; the sample's log: see Logs below. k = N: an evaluation at (t_N, x_N)
//          without commit, for the final sample's reference, desired angles and sliding
//          variables only (its command columns: see Logs).
//   control_rate = f > 0 (a sampled controller, period P = round(1 / (f dt)) steps, a whole
//          number): at the sample instants k = 0, P, 2P, ... < N the law is evaluated once on
//          m_k, after loop.CommitStep(t_k, m_k, omega_k) (none at k = N: no step follows); its
//          output is applied from step k + L (L = round(control_delay / dt) steps, a whole
//          number) and held, zero-order, over every integrator stage of every step until the
//          next applied output. Held is
//          the law's evaluation (T, tau, the squares, Omega_des); the actuator command is
//          loop.Actuate at each stage: ideal u = the held squares (constant over the stages);
//          bldc the ESC's speed loop from the held Omega_des and the stage's true rotor speeds
//          (a real ESC closes its loop far faster than the controller). Until the first output
//          arrives (k < L) the applied evaluation is loop.InitialLog(t, spec.omega0): the rotors
//          kept at their initial speeds (hover by default). The sample's log is the applied
//          evaluation with t = t_k and the reference at t_k.
// so a flight of duration D has N + 1 samples from t = 0 to t = D.
//
// Logs (the sample of step k): the command columns are what the plant received over the step,
// its effective command, not a first-stage sample. With stage evaluation: T, tau, the squares s
// and u are the stage-weighted means sum_s b_s v_s with the plant's integrator weights
// (Plant::stage_weights: RK4 1/6, 1/3, 1/3, 1/6; Euler 1), Omega_des = sqrt(sum_s b_s
// Omega_des_s^2), valid = every stage valid; the reference, desired angles and sliding
// variables are the first stage's (the state at t_k). With a rate: the held evaluation; in bldc
// u is the mean of the ESC's stage voltages. In ideal actuation the sample's rotor speeds are
// the effective ones, sqrt(sum_s b_s max(u_s, 0)) (in bldc: the motor state at t_k).
// FlightSample::saturated: per rotor the weight of the stages that asked for Omega^2 < 0 or
// Omega > Omega_max of the plant (the metrics' time_saturated integrates it). The final sample
// (k = N, no step follows) closes step N - 1 and holds its command: T, tau, the squares,
// Omega_des, u, valid, saturated and (ideal) the rotor speeds are step N - 1's, exactly; its
// state, t and reference are t_N's, and with stage evaluation its desired angles and sliding
// variables the evaluation at x_N (as every sample's first stage); with a rate they are the held
// evaluation's. (A fresh evaluation there is a first-stage sample, which under sign() switching
// is not what any step received: the spike issue 20 found at the right edge of every figure.)
//
// Status rules (in this one place, docs/metrics.md): the metrics' rules (non-finite state,
// runaway, tilt, Z < 0 after lift-off); the plant reporting itself unstable (diverged); the
// plant's battery below its cutoff at the step's start (battery_depleted); the controller's
// output invalid at every sample for MetricsConfig::invalid_time (1 s), or at every sample of a
// shorter flight (diverged: no law flies it, only the fallback); a law's Fault (a loaded or
// Python law's non-finite command: diverged, the reason naming the law); sinking below
// Z = -0.05 m without having lifted off (crashed: it cannot carry its weight). The first non-ok
// status ends the flight; its sample is the last one observed. A sample's time (t, t_end,
// status_time) is k dt as a decimal (SampleClock in flight.cc).
#ifndef QUADSIM_CONTROLLER_SIM_FLIGHT_H_
#define QUADSIM_CONTROLLER_SIM_FLIGHT_H_

#include <atomic>
#include <initializer_list>
#include <vector>

#include <Eigen/Dense>

#include "controller/control/flight_loop.h"
#include "controller/sim/metrics.h"
#include "controller/sim/plant.h"
#include "controller/vehicle/state.h"

namespace quadsim {

struct FlightSpec {
  double duration = 20.0;  // s
  double dt = 1e-3;        // s, the fixed plant step
  State x0;                                           // initial body state
  Eigen::Vector4d omega0 = Eigen::Vector4d::Zero();   // rad/s, initial rotor speeds
  // The controller's timing (see "Timing" above; CheckControlTiming states the rules).
  double control_rate = 0;   // Hz, 0 = stage (the law at every integrator stage)
  double control_delay = 0;  // s, a whole number of steps; only with a rate
  // What the controller reads (null = perfect: the true state). Needs a control_rate. Must
  // outlive the flight; Fly calls its Reset.
  StateSensor* sensor = nullptr;
  MetricsConfig metrics;  // omega_max is taken from the plant's airframe
  const std::atomic<bool>* cancel = nullptr;  // when it becomes true the flight stops early
};

// Sees every sample of a flight, in time order, after the status rules were applied to it.
class FlightObserver {
 public:
  virtual ~FlightObserver() = default;
  // k: the step index of the sample (t = k * dt). last: no sample follows (the final one, or the
  // flight stopped on a status or a cancel).
  virtual void OnSample(const FlightSample& sample, long long k, bool last) = 0;
};

struct FlightOutcome {
  MetricsResult metrics;  // status, status_time and status_reason with every rule applied
  double t_end = 0.0;     // s, time of the last sample
  long long steps = 0;    // plant steps integrated
};

// "" when (rate [Hz], delay [s]) is a valid timing for the step dt [s], with *period_steps and
// *delay_steps set (0 for stage); else what is wrong: rate finite and >= 0, its period 1/rate a
// whole number (>= 1) of steps (within 1e-9 relative); delay finite, >= 0, a whole number of
// steps, and 0 unless rate > 0. Either pointer may be null.
std::string CheckControlTiming(double rate, double delay, double dt, long long* period_steps,
                               long long* delay_steps);

// Flies `loop` (Reset first) on `plant` (Reset to spec.x0, spec.omega0). Throws what the plant
// throws on an internal failure, std::invalid_argument on a bad timing (CheckControlTiming) or a
// sensor without a control_rate.
FlightOutcome Fly(Plant* plant, FlightLoop* loop, const FlightSpec& spec,
                  std::initializer_list<FlightObserver*> observers = {});

// An observer that keeps every sample (tests, small tools).
class SampleRecorder : public FlightObserver {
 public:
  void OnSample(const FlightSample& sample, long long, bool) override {
    samples.push_back(sample);
  }
  std::vector<FlightSample> samples;
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_SIM_FLIGHT_H_
