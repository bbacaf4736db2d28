#include "controller/sim/metrics.h"

#include <algorithm>
#include <cmath>

#include "controller/vehicle/angles.h"

namespace quadsim {
namespace {

// Channel values (actual, reference) of a sample.
void ChannelValues(const State& x, const FlightLog& log, std::array<double, kNumChannels>* y,
                   std::array<double, kNumChannels>* r) {
  for (int i = 0; i < 3; ++i) {
    (*y)[i] = x.p_W[i];
    (*r)[i] = log.ref.p[i];
  }
  (*y)[3] = x.euler.x();
  (*r)[3] = log.euler_des.x();
  (*y)[4] = x.euler.y();
  (*r)[4] = log.euler_des.y();
  (*y)[5] = x.euler.z();
  (*r)[5] = log.ref.psi;
}

}  // namespace

const char* ToString(FlightStatus status) {
  switch (status) {
    case FlightStatus::kDiverged:
      return "diverged";
    case FlightStatus::kCrashed:
      return "crashed";
    case FlightStatus::kBatteryDepleted:
      return "battery_depleted";
    case FlightStatus::kError:
      return "error";
    case FlightStatus::kOk:
    default:
      return "ok";
  }
}

bool ParseFlightStatus(const std::string& text, FlightStatus* status) {
  for (FlightStatus s : {FlightStatus::kOk, FlightStatus::kDiverged, FlightStatus::kCrashed,
                         FlightStatus::kBatteryDepleted, FlightStatus::kError}) {
    if (text == ToString(s)) {
      *status = s;
      return true;
    }
  }
  return false;
}

std::ostream& operator<<(std::ostream& os, FlightStatus status) { return os << ToString(status); }

const char* ChannelName(int channel) {
  static const char* kNames[kNumChannels] = {"x", "y", "z", "phi", "theta", "psi"};
  return channel >= 0 && channel < kNumChannels ? kNames[channel] : "?";
}

MetricsAccumulator::MetricsAccumulator(const MetricsConfig& config) : config_(config) {}

void MetricsAccumulator::Add(const FlightSample& s) {
  if (s.estimated && result_.status == FlightStatus::kOk) {
    Eigen::Matrix<double, 12, 1> e;
    e << s.measured.p_W - s.x.p_W, s.measured.v_W - s.x.v_W, s.measured.euler - s.x.euler,
        s.measured.w_B - s.x.w_B;
    e[8] = WrapAngle(e[8]);
    result_.estimation.on = true;
    est_sq_ += e.cwiseProduct(e);
    ++result_.estimation.samples;
    if (std::isfinite(s.estimate.nees)) {
      nees_sum_ += s.estimate.nees;
      ++nees_n_;
    }
    result_.estimation.gated = s.estimate.gated;
  }
  if (s.saturated.allFinite() && std::isfinite(s.saturated_any)) {
    AddSample(s.t, s.x, s.omega, s.log, &s.saturated, s.saturated_any);
  } else {
    AddSample(s.t, s.x, s.omega, s.log, nullptr, 0.0);
  }
}

void MetricsAccumulator::Add(double t, const State& x, const Eigen::Vector4d& omega,
                             const FlightLog& log) {
  AddSample(t, x, omega, log, nullptr, 0.0);
}

void MetricsAccumulator::AddSample(double t, const State& x, const Eigen::Vector4d& omega,
                                   const FlightLog& log, const Eigen::Vector4d* saturated,
                                   double saturated_any) {
  if (result_.status == FlightStatus::kDiverged) return;
  // status
  std::string reason;
  if (!x.AllFinite()) {
    reason = "non-finite state";
  } else if (x.p_W.norm() > config_.runaway_position) {
    reason = "|p| > " + std::to_string(config_.runaway_position) + " m";
  } else if (std::abs(x.euler.x()) > config_.tilt_limit ||
             std::abs(x.euler.y()) > config_.tilt_limit) {
    reason = "|phi| or |theta| > " + std::to_string(config_.tilt_limit) + " rad";
  }
  if (!reason.empty()) {
    result_.status = FlightStatus::kDiverged;
    result_.status_time = t;
    result_.status_reason = reason;
    return;
  }
  if (x.p_W.z() > config_.lift_off_height) lifted_off_ = true;
  if (lifted_off_ && x.p_W.z() < 0.0 && result_.status == FlightStatus::kOk) {
    result_.status = FlightStatus::kCrashed;
    result_.status_time = t;
    result_.status_reason = "Z < 0 after lift-off";
  }

  std::array<double, kNumChannels> y{}, r{};
  ChannelValues(x, log, &y, &r);
  std::array<double, kNumChannels> e{};
  for (int i = 0; i < kNumChannels; ++i) e[i] = y[i] - r[i];
  e[5] = WrapAngle(e[5]);
  const Eigen::Vector4d u(log.thrust, log.torque.x(), log.torque.y(), log.torque.z());
  const double s_max = config_.omega_max * config_.omega_max;
  Eigen::Vector4d sat;
  for (int i = 0; i < 4; ++i) {
    sat[i] = (log.squares[i] > s_max || log.squares[i] < 0.0) ? 1.0 : 0.0;
    if (std::isfinite(omega[i])) {
      result_.peak_omega[i] = std::max(result_.peak_omega[i], std::abs(omega[i]));
    }
  }
  double sat_any = sat.maxCoeff();
  if (saturated != nullptr) {
    sat = *saturated;
    sat_any = saturated_any;
  }
  for (int i = 0; i < 4; ++i) {
    if (sat[i] > 0.0 && std::isnan(result_.first_saturated[i])) result_.first_saturated[i] = t;
  }
  if (sat_any > 0.0 && std::isnan(result_.first_any_saturated)) result_.first_any_saturated = t;

  if (n_ == 0) {
    t0_ = t;
    for (int i = 0; i < kNumChannels; ++i) {
      step_[i].r0 = r[i];
      step_[i].y0 = y[i];
    }
  } else {
    const double dt = t - t_prev_;
    const double ta = t_prev_ - t0_, tb = t - t0_;
    for (int i = 0; i < kNumChannels; ++i) {
      ChannelMetrics& c = result_.channel[i];
      const double a = e_prev_[i], b = e[i];
      c.iae += 0.5 * dt * (std::abs(a) + std::abs(b));
      c.ise += 0.5 * dt * (a * a + b * b);
      c.itae += 0.5 * dt * (ta * std::abs(a) + tb * std::abs(b));
      c.itse += 0.5 * dt * (ta * a * a + tb * b * b);
    }
    result_.chattering += (u - u_prev_).cwiseAbs();
    result_.time_saturated += 0.5 * dt * (sat + sat_prev_);
    result_.time_any_saturated += 0.5 * dt * (sat_any + sat_any_prev_);
  }

  // step metrics
  for (int i = 0; i < kNumChannels; ++i) {
    StepTrack& st = step_[i];
    if (!st.constant_ref) continue;
    if (std::abs(r[i] - st.r0) > 1e-12 * std::max(1.0, std::abs(st.r0))) {
      st.constant_ref = false;
      continue;
    }
    const double step = st.r0 - st.y0;
    if (std::abs(step) < 1e-9) continue;
    const double q = (y[i] - st.y0) / step;  // progress, 1 at the target
    const double q_prev = n_ == 0 ? 0.0 : (y_prev_[i] - st.y0) / step;
    auto crossing = [&](double level) {
      // time at which q crosses `level` between the previous and this sample
      if (n_ == 0 || q == q_prev) return t;
      return t_prev_ + (t - t_prev_) * (level - q_prev) / (q - q_prev);
    };
    if (std::isnan(st.t_low) && q >= config_.rise_low) st.t_low = crossing(config_.rise_low);
    if (std::isnan(st.t_high) && q >= config_.rise_high) st.t_high = crossing(config_.rise_high);
    const double band = config_.settling_band;  // in units of the step
    const double dev = std::abs(1.0 - q), dev_prev = std::abs(1.0 - q_prev);
    if (dev > band) {
      st.t_last_out = t;  // outside: settling not before the next entry
      st.entered = NAN;
    } else if (n_ > 0 && dev_prev > band) {
      // entered the band between the samples: interpolate |1 - q| = band
      st.entered = t_prev_ + (t - t_prev_) * (dev_prev - band) / (dev_prev - dev);
    }
    st.extreme = std::max(st.extreme, q - 1.0);
  }

  e_prev_ = e;
  y_prev_ = y;
  u_prev_ = u;
  sat_prev_ = sat;
  sat_any_prev_ = sat_any;
  t_prev_ = t;
  ++n_;
}

MetricsResult MetricsAccumulator::Finish() const {
  MetricsResult out = result_;
  out.duration = n_ > 1 ? t_prev_ - t0_ : 0.0;
  if (out.estimation.samples > 0) {
    out.estimation.rms = (est_sq_ / static_cast<double>(out.estimation.samples)).cwiseSqrt();
  }
  if (nees_n_ > 0) out.estimation.mean_nees = nees_sum_ / static_cast<double>(nees_n_);
  if (out.duration > 0.0) out.chattering /= out.duration;
  for (int i = 0; i < kNumChannels; ++i) {
    const StepTrack& st = step_[i];
    ChannelMetrics& c = out.channel[i];
    const double step = st.r0 - st.y0;
    if (!st.constant_ref || std::abs(step) < 1e-9 || n_ < 2) continue;
    if (!std::isnan(st.t_low) && !std::isnan(st.t_high)) c.rise_time = st.t_high - st.t_low;
    // settled if inside the band at the end; the time of the last entry (from t0)
    if (!std::isnan(st.entered)) c.settling_time = st.entered - t0_;
    else if (std::isnan(st.t_last_out)) c.settling_time = 0.0;
    c.overshoot = std::max(0.0, st.extreme) * std::abs(step);
    c.overshoot_pct = 100.0 * std::max(0.0, st.extreme);
  }
  return out;
}

MetricsResult ComputeMetrics(const std::vector<FlightSample>& samples,
                             const MetricsConfig& config) {
  MetricsAccumulator acc(config);
  for (const FlightSample& s : samples) acc.Add(s);
  return acc.Finish();
}

}  // namespace quadsim
