// Flight metrics (docs/metrics.md), computed streaming: Add one sample per step, then Finish.
//
// Channels are X, Y, Z, phi, theta, psi (index 0..5). Errors are actual - reference; phi and
// theta are against phi_des/theta_des of the controller, psi against the reference psi.
// Integrals use the trapezoid rule between consecutive samples. Step metrics (rise, settling,
// overshoot) apply to every channel whose reference stays constant over the whole run and differs
// from the channel's first value; otherwise they are reported as not applicable (NaN).
#ifndef QUADSIM_CONTROLLER_METRICS_H_
#define QUADSIM_CONTROLLER_METRICS_H_

#include <array>
#include <ostream>
#include <cmath>
#include <vector>
#include <string>

#include <Eigen/Dense>

#include "controller/vehicle/airframe.h"
#include "controller/control/flight_loop.h"
#include "controller/vehicle/state.h"

namespace quadsim {

// How a flight ended (docs/metrics.md). kError is not a flight outcome but a run that could not
// be completed (an internal failure); the metrics never set it. kBatteryDepleted: the plant's
// battery fell below its cutoff (controller/vehicle/battery.h; set by the engine, not the metrics).
enum class FlightStatus { kOk, kDiverged, kCrashed, kError, kBatteryDepleted };
// "ok" | "diverged" | "crashed" | "error" | "battery_depleted": the text in metrics.json and the
// studies' tables.
const char* ToString(FlightStatus status);
// The inverse of ToString; false for any other text.
bool ParseFlightStatus(const std::string& text, FlightStatus* status);
std::ostream& operator<<(std::ostream& os, FlightStatus status);

constexpr int kNumChannels = 6;
// "x", "y", "z", "phi", "theta", "psi".
const char* ChannelName(int channel);

struct MetricsConfig {
  double runaway_position = 1e3;    // m, |p| beyond this is "diverged"
  double tilt_limit = 1.5;          // rad, |phi| or |theta| beyond this is "diverged"
  double lift_off_height = 0.05;    // m, Z above this counts as lift-off
  // s: the controller's output invalid at every sample for this long (or at every sample of a
  // shorter flight) is "diverged" (the flight engine's rule, controller/sim/flight.h). 1 s: five
  // times the longest invalid span of a shipped flight (0.20 s, the negative-thrust phase of
  // wind.yaml's take-off; docs/metrics.md).
  double invalid_time = 1.0;
  double settling_band = 0.02;      // fraction of the step size (2 %)
  double rise_low = 0.1, rise_high = 0.9;  // fractions of the step size (10-90 %)
  double omega_max = 400.0 * 3.14159265358979323846;  // rad/s, rotor saturation level
};

struct ChannelMetrics {
  double iae = 0.0, ise = 0.0, itae = 0.0, itse = 0.0;  // of the error e = y - r
  // Step metrics, NaN where not applicable (see the file comment).
  double rise_time = NAN;      // s, 10 % to 90 % of the step (linear interpolation)
  double settling_time = NAN;  // s, from t0 until the error stays within 2 % of the step
  double overshoot = NAN;      // m or rad, beyond the target in the step's direction (>= 0)
  double overshoot_pct = NAN;  // % of the step size
};

struct MetricsResult {
  FlightStatus status = FlightStatus::kOk;
  double status_time = NAN;    // s, when the status changed from ok (NaN if ok)
  std::string status_reason;   // e.g. "non-finite state", "|p| > 1000 m", "Z < 0"
  double duration = 0.0;       // s, first to last sample
  std::array<ChannelMetrics, kNumChannels> channel;
  // Chattering index: total variation per second of T [N/s], tau_phi, tau_theta, tau_psi [N m/s].
  Eigen::Vector4d chattering = Eigen::Vector4d::Zero();
  Eigen::Vector4d peak_omega = Eigen::Vector4d::Zero();     // rad/s, per rotor (plant speeds)
  // s, per rotor: time the command asked for more than Omega_max or a negative Omega^2
  // (trapezoid of the samples' stage-weighted fractions, FlightSample::saturated).
  Eigen::Vector4d time_saturated = Eigen::Vector4d::Zero();
  // s, per rotor: the first sample at which it was asked so (NaN: never).
  Eigen::Vector4d first_saturated = Eigen::Vector4d::Constant(NAN);
  // s: the time during which at least one rotor was, and the first such sample (NaN: never).
  double time_any_saturated = 0.0;
  double first_any_saturated = NAN;
  // time_saturated and time_any_saturated as fractions of the flight's duration (0 for none).
  Eigen::Vector4d saturated_fraction() const {
    return duration > 0.0 ? Eigen::Vector4d(time_saturated / duration) : Eigen::Vector4d::Zero();
  }
  double any_saturated_fraction() const {
    return duration > 0.0 ? time_any_saturated / duration : 0.0;
  }
  double iae_position_sum() const { return channel[0].iae + channel[1].iae + channel[2].iae; }
  // With an estimator (FlightSample::estimated): the estimate the law read against the true
  // state, over the samples up to the status (docs/metrics.md, "Estimation").
  struct Estimation {
    bool on = false;
    // RMS over the samples of estimate - truth: x, y, z [m], vx, vy, vz [m/s], phi, theta,
    // psi [rad] (psi wrapped to (-pi, pi]), p, q, r [rad/s]
    Eigen::Matrix<double, 12, 1> rms = Eigen::Matrix<double, 12, 1>::Zero();
    double mean_nees = NAN;  // over the samples with a finite NEES (NaN: none)
    long long samples = 0;
    long long gated = 0;  // measurements gated by the end
  } estimation;
};

class MetricsAccumulator {
 public:
  explicit MetricsAccumulator(const MetricsConfig& config = MetricsConfig());
  // Adds the sample at time t (increasing). Samples after a diverged status are ignored for
  // the integrals (their state may be garbage).
  void Add(const FlightSample& sample);
  // The same with the saturation flags of log.squares (a sample not from the flight engine).
  void Add(double t, const State& x, const Eigen::Vector4d& omega, const FlightLog& log);
  // Current status (so a runner can stop early on divergence).
  FlightStatus status() const { return result_.status; }
  int num_samples() const { return n_; }
  // Final result (can be called at any time; does not change the accumulator).
  MetricsResult Finish() const;

 private:
  struct StepTrack {
    bool constant_ref = true;
    double r0 = 0.0, y0 = 0.0;
    double t_low = NAN, t_high = NAN;  // first crossings of the 10 % / 90 % levels
    double t_last_out = NAN;           // last sample time outside the band
    double entered = NAN;              // time of the last entry into the band (NaN: outside)
    double extreme = 0.0;              // largest excursion past the target (signed by step)
  };
  MetricsConfig config_;
  MetricsResult result_;
  int n_ = 0;
  double t0_ = 0.0, t_prev_ = 0.0;
  std::array<double, kNumChannels> y_prev_{}, e_prev_{};
  std::array<StepTrack, kNumChannels> step_{};
  Eigen::Vector4d u_prev_ = Eigen::Vector4d::Zero();
  void AddSample(double t, const State& x, const Eigen::Vector4d& omega, const FlightLog& log,
                 const Eigen::Vector4d* saturated, double saturated_any);
  Eigen::Vector4d sat_prev_ = Eigen::Vector4d::Zero();
  Eigen::Matrix<double, 12, 1> est_sq_ = Eigen::Matrix<double, 12, 1>::Zero();  // sums
  double nees_sum_ = 0.0;
  long long nees_n_ = 0;
  double sat_any_prev_ = 0.0;
  bool lifted_off_ = false;
};

// Convenience: metrics of a whole recorded series.
MetricsResult ComputeMetrics(const std::vector<FlightSample>& samples,
                             const MetricsConfig& config = MetricsConfig());

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_METRICS_H_
