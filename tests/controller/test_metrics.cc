// Flight metrics (docs/metrics.md) against closed forms on synthetic signals.
#include <cmath>
#include <functional>
#include <limits>

#include <gtest/gtest.h>

#include "controller/sim/metrics.h"

namespace quadsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Feeds samples t = 0, dt, ..., T with X(t) = x(t) against x_des = 0 (other channels at their
// reference), Z held at 1 m (lifted off, no crash).
MetricsResult Feed(double duration, double dt, const std::function<double(double)>& x,
                   const std::function<void(double, State*, FlightLog*)>& edit = nullptr) {
  MetricsAccumulator acc;
  const long n = std::lround(duration / dt);
  for (long k = 0; k <= n; ++k) {
    const double t = k * dt;
    State s;
    s.p_W << x(t), 0, 1;
    FlightLog log;
    log.ref.p << 0, 0, 1;
    log.squares.setConstant(1e5);
    if (edit) edit(t, &s, &log);
    acc.Add(t, s, Eigen::Vector4d::Constant(300), log);
  }
  return acc.Finish();
}

TEST(Metrics, IntegralsOfAnExponentialError) {
  // e(t) = A e^{-t/tau} over [0, T]
  const double a = 2.0, tau = 0.7, T = 5.0, dt = 1e-3;
  const MetricsResult m = Feed(T, dt, [&](double t) { return a * std::exp(-t / tau); });
  const double q = std::exp(-T / tau), q2 = q * q;
  const double iae = a * tau * (1 - q);
  const double ise = a * a * tau / 2 * (1 - q2);
  const double itae = a * tau * tau * (1 - (1 + T / tau) * q);
  const double itse = a * a * tau * tau / 4 * (1 - (1 + 2 * T / tau) * q2);
  // trapezoid rule: error T dt^2 / 12 max|f''| <= 5 * 1e-6 / 12 * a * 4 / tau^2 = 7e-6; relative
  // to the integrals (>= 0.7): 1e-5
  const ChannelMetrics& c = m.channel[0];
  EXPECT_NEAR(c.iae, iae, 1e-5 * iae);
  EXPECT_NEAR(c.ise, ise, 1e-5 * ise);
  EXPECT_NEAR(c.itae, itae, 1e-5 * itae);
  EXPECT_NEAR(c.itse, itse, 1e-5 * itse);
  // the other channels have no error
  for (int ch = 1; ch < kNumChannels; ++ch) EXPECT_EQ(m.channel[ch].iae, 0.0);
  EXPECT_EQ(m.status, FlightStatus::kOk);
  EXPECT_NEAR(m.duration, T, 1e-12);
  // IAE of |sin|: sign changes are integrated by the trapezoid too (2 per half period)
  const MetricsResult s = Feed(10.0, 1e-3, [](double t) { return std::sin(kPi * t); });
  EXPECT_NEAR(s.channel[0].iae, 10 * 2 / kPi, 2e-5);  // T dt^2/12 pi^2 = 8e-6
}

// A step of size `step` from y0 in channel X (reference y0 + step from t = 0).
MetricsResult FeedStep(double y0, double step, const std::function<double(double)>& q) {
  return Feed(10.0, 1e-3, [&](double t) { return y0 + step * q(t); },
              [&](double, State*, FlightLog* log) { log->ref.p.x() = y0 + step; });
}

TEST(Metrics, StepMetricsOfAFirstOrderResponse) {
  // y = 1 - e^{-t/tau}: rise 10-90 % = tau ln 9, settling (2 %) = tau ln 50, no overshoot
  const double tau = 0.5;
  for (double step : {4.0, -3.0}) {
    const MetricsResult m = FeedStep(1.0, step, [&](double t) { return 1 - std::exp(-t / tau); });
    const ChannelMetrics& c = m.channel[0];
    // crossings are interpolated linearly between 1 ms samples: error dt^2/8 |q''|/|q'| <= 1e-6/4
    EXPECT_NEAR(c.rise_time, tau * std::log(9.0), 1e-6) << step;
    EXPECT_NEAR(c.settling_time, tau * std::log(50.0), 1e-6) << step;
    EXPECT_EQ(c.overshoot, 0.0);
  }
}

TEST(Metrics, StepMetricsOfARampAndAnOvershoot) {
  // q(t): ramp to 1.1 at t = 1 s, back to 1 at t = 2 s, then held
  auto q = [](double t) { return t < 1 ? 1.1 * t : (t < 2 ? 1.1 - 0.1 * (t - 1) : 1.0); };
  const MetricsResult m = FeedStep(0.0, 4.0, q);
  const ChannelMetrics& c = m.channel[0];
  // rise: q = 0.1 at t = 0.1/1.1, q = 0.9 at 0.9/1.1 (piecewise linear: interpolation exact)
  EXPECT_NEAR(c.rise_time, 0.8 / 1.1, 1e-9);
  // settling: |1 - q| <= 0.02 from 1.1 - 0.1 (t - 1) = 1.02, t = 1.8 s
  EXPECT_NEAR(c.settling_time, 1.8, 1e-9);
  // overshoot 0.1 of a 4 m step: 0.4 m, 10 %
  EXPECT_NEAR(c.overshoot, 0.4, 1e-9);
  EXPECT_NEAR(c.overshoot_pct, 10.0, 1e-7);
  // a moving reference has no step metrics
  const MetricsResult r = Feed(2.0, 1e-3, [](double t) { return t; },
                               [](double t, State*, FlightLog* log) { log->ref.p.x() = 2 * t; });
  EXPECT_TRUE(std::isnan(r.channel[0].rise_time));
  EXPECT_TRUE(std::isnan(r.channel[0].overshoot));
}

TEST(Metrics, ChatteringIndexAndSaturation) {
  // T(t) = 10 + A sin(2 pi f t) over whole periods: total variation 4 A per period
  const double amp = 3.0, f = 5.0;
  const MetricsResult m = Feed(2.0, 1e-4, [](double) { return 0.0; },
                               [&](double t, State*, FlightLog* log) {
                                 log->thrust = 10 + amp * std::sin(2 * kPi * f * t);
                                 log->torque.z() = t < 1 ? 0.0 : 0.5;  // one step of 0.5
                                 // rotor 2 asks for more than Omega_max^2 during [0.5, 1.5]
                                 if (t >= 0.5 && t <= 1.5) log->squares[1] = 1e7;
                               });
  // sampled at 2000 points per period the variation is exact at the extrema to O(dt^2): 1e-5
  EXPECT_NEAR(m.chattering[0], 4 * amp * f, 1e-3);
  EXPECT_NEAR(m.chattering[3], 0.5 / 2.0, 1e-12);
  // saturated time: 1 s, to the trapezoid's half-step at each edge
  EXPECT_NEAR(m.time_saturated[1], 1.0, 2.1e-4);  // +-1 sample at each edge (round-off of k dt)
  EXPECT_EQ(m.time_saturated[0], 0.0);
  EXPECT_DOUBLE_EQ(m.peak_omega[0], 300.0);
}

TEST(Metrics, StatusDivergedAndCrashedWithTime) {
  // non-finite state at t = 1.5 s: diverged then, integrals stop there
  MetricsResult m = Feed(3.0, 1e-3, [](double t) {
    return t >= 1.5 ? std::numeric_limits<double>::quiet_NaN() : 1.0;
  });
  EXPECT_EQ(m.status, FlightStatus::kDiverged);
  EXPECT_NEAR(m.status_time, 1.5, 1e-12);
  EXPECT_NEAR(m.channel[0].iae, 1.5 - 1e-3, 1e-9);  // the last good sample at 1.499 s
  EXPECT_STREQ(ToString(m.status), "diverged");
  // tilt beyond 1.5 rad: diverged
  m = Feed(2.0, 1e-3, [](double) { return 0.0; },
           [](double t, State* s, FlightLog*) { s->euler.x() = t > 1.0 ? 1.6 : 0.0; });
  EXPECT_EQ(m.status, FlightStatus::kDiverged);
  EXPECT_NEAR(m.status_time, 1.001, 1e-12);
  // in pitch likewise (issue 20: a rule on roll alone passed the suite), and in either sign
  for (const double theta : {1.6, -1.6}) {
    m = Feed(2.0, 1e-3, [](double) { return 0.0; },
             [theta](double t, State* s, FlightLog*) { s->euler.y() = t > 1.0 ? theta : 0.0; });
    EXPECT_EQ(m.status, FlightStatus::kDiverged) << theta;
    EXPECT_NEAR(m.status_time, 1.001, 1e-12) << theta;
    EXPECT_NE(m.status_reason.find("theta"), std::string::npos) << m.status_reason;
  }
  // just inside the limit in both: ok
  m = Feed(2.0, 1e-3, [](double) { return 0.0; }, [](double, State* s, FlightLog*) {
    s->euler.x() = 1.49;
    s->euler.y() = -1.49;
  });
  EXPECT_EQ(m.status, FlightStatus::kOk) << m.status_reason;
  // Z below 0 after lift-off: crashed
  m = Feed(2.0, 1e-3, [](double) { return 0.0; },
           [](double t, State* s, FlightLog*) { s->p_W.z() = 1.0 - t; });
  EXPECT_EQ(m.status, FlightStatus::kCrashed);
  EXPECT_NEAR(m.status_time, 1.001, 1e-9);
  EXPECT_STREQ(ToString(m.status), "crashed");
  // psi errors wrap: psi = pi - 0.1 against psi_des = -pi + 0.1 is 0.2 rad apart
  m = Feed(1.0, 1e-3, [](double) { return 0.0; }, [](double, State* s, FlightLog* log) {
    s->euler.z() = kPi - 0.1;
    log->ref.psi = -kPi + 0.1;
  });
  EXPECT_NEAR(m.channel[5].iae, 0.2, 1e-9);
}

}  // namespace
}  // namespace quadsim
