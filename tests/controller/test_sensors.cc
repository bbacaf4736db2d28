// The sensor model (controller/sensors/, docs/sensors.md) against its definitions: white noise
// and random-walk statistics over long runs, latency as an exact shift, sample and hold,
// attitude noise as a body-frame rotation, determinism, and the refusals.
//
// Statistical tolerances: every check of a sample statistic allows 5 standard errors of that
// statistic (computed from the sample count in each test), so a correct model fails one check
// with probability below 6e-7 while a model off by the stated margin fails it for certain; the
// draws are seeded, so each test is also exactly repeatable.
#include <cmath>
#include <cstring>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "controller/sensors/measured_state.h"
#include "controller/sensors/sensors.h"

namespace quadsim {
namespace {

constexpr double kDt = 1e-3;

std::unique_ptr<MeasuredStateSensor> Make(const SensorConfig& c, double dt = kDt) {
  std::string error;
  auto s = MeasuredStateSensor::Create(c, dt, &error);
  EXPECT_TRUE(s) << error;
  return s;
}

// A true state that changes at every step (so a shift or a hold is visible).
State Truth(long long k) {
  const double t = k * kDt;
  State x;
  x.p_W << std::sin(t), 2.0 + std::cos(0.7 * t), 1.0 + 0.1 * t;
  x.v_W << std::cos(t), -0.7 * std::sin(0.7 * t), 0.1;
  x.w_B << 0.3 * std::sin(2 * t), 0.2 * std::cos(3 * t), 0.1 + 0.05 * t;
  x.euler << 0.2 * std::sin(t), -0.1 * std::cos(t), 0.5 + 0.3 * t;
  return x;
}

struct Stats {
  double mean = 0, std = 0;
};
Stats Of(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= v.size();
  for (double x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(s.std / (v.size() - 1));
  return s;
}

TEST(Sensors, PerfectIsTheTrueStateBitForBit) {
  auto s = Make(SensorConfig{});
  for (long long k = 0; k < 1000; ++k) {
    const State x = Truth(k), m = s->Measure(k, k * kDt, x);
    EXPECT_EQ(std::memcmp(&x, &m, sizeof(State)), 0) << k;
  }
}

TEST(Sensors, WhiteNoiseHasItsStandardDeviationMeanZeroAndNoMemory) {
  // GIVEN position noise sigma per axis at every step, a constant true position
  SensorConfig c;
  const Eigen::Vector3d sigma(0.01, 0.02, 0.005);
  c.channel[kSensorPosition].noise = sigma;
  auto s = Make(c);
  const int n = 200000;
  std::vector<std::vector<double>> e(3);
  State x;
  x.p_W << 1, 2, 3;
  for (long long k = 0; k < n; ++k) {
    const State m = s->Measure(k, k * kDt, x);
    for (int i = 0; i < 3; ++i) e[i].push_back(m.p_W[i] - x.p_W[i]);
    // THEN the other channels are untouched
    ASSERT_EQ(m.v_W, x.v_W);
    ASSERT_EQ(m.euler, x.euler);
  }
  for (int i = 0; i < 3; ++i) {
    const Stats st = Of(e[i]);
    // mean: standard error sigma / sqrt(n); std: relative standard error 1 / sqrt(2 (n - 1))
    EXPECT_NEAR(st.mean, 0.0, 5 * sigma[i] / std::sqrt(n)) << i;
    EXPECT_NEAR(st.std / sigma[i], 1.0, 5 / std::sqrt(2.0 * (n - 1))) << i;
    // white: the lag-1 autocorrelation of independent draws has standard error 1 / sqrt(n)
    double r1 = 0;
    for (int k = 1; k < n; ++k) r1 += e[i][k] * e[i][k - 1];
    r1 /= (n - 1) * st.std * st.std;
    EXPECT_NEAR(r1, 0.0, 5 / std::sqrt(n)) << i;
  }
}

TEST(Sensors, ConstantBiasShiftsTheMean) {
  SensorConfig c;
  SensorChannel& v = c.channel[kSensorVelocity];
  v.noise.setConstant(0.05);
  v.bias << 0.1, -0.2, 0.03;
  v.rate = 100;  // 10 steps: n samples of independent noise
  auto s = Make(c);
  const int n = 20000;
  std::vector<std::vector<double>> e(3);
  for (long long k = 0; k < 10LL * n; ++k) {
    const State x = Truth(k);
    const State m = s->Measure(k, k * kDt, x);
    if (k % 10 == 0) {
      for (int i = 0; i < 3; ++i) e[i].push_back(m.v_W[i] - x.v_W[i]);
    }
  }
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(Of(e[i]).mean, v.bias[i], 5 * 0.05 / std::sqrt(n)) << i;
  }
}

TEST(Sensors, RandomWalkVarianceGrowsAsSigmaSquaredTimesT) {
  // GIVEN body rates with a bias random walk only (density sigma_rw rad/s/sqrt(s)), sampled at
  // 200 Hz, over M independent seeds
  const double sigma_rw = 0.02;
  SensorConfig c;
  c.channel[kSensorRates].random_walk.setConstant(sigma_rw);
  c.channel[kSensorRates].rate = 200;
  const int m_seeds = 2000;
  const std::vector<long long> at = {5, 100, 1000, 3000};  // steps: t = 5 ms .. 3 s
  std::vector<std::vector<double>> b(at.size());
  const State x = Truth(0);
  for (int seed = 1; seed <= m_seeds; ++seed) {
    c.seed = seed;
    auto s = Make(c);
    std::size_t next = 0;
    for (long long k = 0; k <= at.back(); ++k) {
      const State m = s->Measure(k, k * kDt, x);
      if (k == at[next]) {
        for (int i = 0; i < 3; ++i) b[next].push_back(m.w_B[i] - x.w_B[i]);
        ++next;
      }
    }
  }
  for (std::size_t a = 0; a < at.size(); ++a) {
    // THEN at step k the bias read is that of the last sample j = floor(k / 5), after j walk
    // steps of 5 ms: variance sigma_rw^2 * t_j with t_j = 5 ms * j (the discrete Wiener process
    // at the sample instants). 3 M independent values: the sample variance has relative standard
    // error sqrt(2 / (3 M - 1)) = 1.8 %, the mean standard error sqrt(var / (3 M)).
    const double t_j = (at[a] / 5) * 5 * kDt;
    const double var = sigma_rw * sigma_rw * t_j;
    const Stats st = Of(b[a]);
    const double n = static_cast<double>(b[a].size());
    EXPECT_NEAR(st.mean, 0.0, 5 * std::sqrt(var / n)) << at[a];
    EXPECT_NEAR(st.std * st.std / var, 1.0, 5 * std::sqrt(2.0 / (n - 1))) << at[a];
  }
}

TEST(Sensors, RandomWalkIncrementsHaveVarianceSigmaSquaredTimesThePeriod) {
  // One long run: the increments b_{j+1} - b_j are independent N(0, sigma_rw^2 P dt).
  const double sigma_rw = 0.5;
  SensorConfig c;
  c.channel[kSensorPosition].random_walk.setConstant(sigma_rw);
  c.channel[kSensorPosition].rate = 250;  // P = 4 steps
  auto s = Make(c);
  const State x = Truth(0);
  const int n = 100000;
  std::vector<double> inc;
  double prev = 0;
  for (long long k = 0; k <= 4LL * n; k += 1) {
    const double e = s->Measure(k, k * kDt, x).p_W.x() - x.p_W.x();
    if (k % 4 == 0) {
      if (k > 0) inc.push_back(e - prev);
      prev = e;
    }
  }
  const Stats st = Of(inc);
  const double var = sigma_rw * sigma_rw * 4 * kDt;
  EXPECT_NEAR(st.mean, 0.0, 5 * std::sqrt(var / n));
  EXPECT_NEAR(st.std * st.std / var, 1.0, 5 * std::sqrt(2.0 / (n - 1)));
}

TEST(Sensors, LatencyShiftsTheMeasuredSignalByExactlyItsValue) {
  // GIVEN the same noisy, biased, walking channels at 200 Hz with and without 7 ms latency
  SensorConfig a;
  for (int ch = 0; ch < kNumSensorChannels; ++ch) {
    a.channel[ch].rate = 200;
    a.channel[ch].noise.setConstant(0.01);
    a.channel[ch].bias.setConstant(0.002);
    a.channel[ch].random_walk.setConstant(0.01);
  }
  SensorConfig b = a;
  for (int ch = 0; ch < kNumSensorChannels; ++ch) b.channel[ch].latency = 0.007;
  auto sa = Make(a), sb = Make(b);
  std::vector<State> ma, mb;
  for (long long k = 0; k < 3000; ++k) {
    ma.push_back(sa->Measure(k, k * kDt, Truth(k)));
    mb.push_back(sb->Measure(k, k * kDt, Truth(k)));
  }
  // THEN the delayed signal is the undelayed one 7 steps earlier, bit for bit; before the
  // first sample arrives it is the first sample
  for (long long k = 0; k < 3000; ++k) {
    const State& want = ma[k >= 7 ? k - 7 : 0];
    ASSERT_EQ(std::memcmp(&mb[k], &want, sizeof(State)), 0) << k;
  }
}

TEST(Sensors, ExactChannelWithLatencyReadsTheTrueValueSampledAtTMinusLatency) {
  SensorConfig c;
  c.channel[kSensorPosition].rate = 200;      // P = 5
  c.channel[kSensorPosition].latency = 0.003;  // L = 3
  auto s = Make(c);
  for (long long k = 0; k < 500; ++k) {
    const State m = s->Measure(k, k * kDt, Truth(k));
    const long long sampled = k < 3 ? 0 : (k - 3) / 5 * 5;
    ASSERT_EQ(m.p_W, Truth(sampled).p_W) << k;
    ASSERT_EQ(m.v_W, Truth(k).v_W) << k;  // the other channels: perfect
  }
}

TEST(Sensors, SampleAndHoldChangesOnlyAtSampleInstants) {
  SensorConfig c;
  c.channel[kSensorRates].rate = 250;  // P = 4
  c.channel[kSensorRates].noise.setConstant(0.01);
  c.channel[kSensorAttitude].rate = 100;  // P = 10
  c.channel[kSensorAttitude].noise.setConstant(0.001);
  auto s = Make(c);
  State prev;
  int changes_rates = 0, changes_att = 0;
  for (long long k = 0; k < 2000; ++k) {
    const State m = s->Measure(k, k * kDt, Truth(k));
    if (k > 0) {
      if (k % 4 == 0) {
        EXPECT_NE(m.w_B, prev.w_B) << k;
        ++changes_rates;
      } else {
        EXPECT_EQ(m.w_B, prev.w_B) << k;
      }
      if (k % 10 == 0) {
        EXPECT_NE(m.euler, prev.euler) << k;
        ++changes_att;
      } else {
        EXPECT_EQ(m.euler, prev.euler) << k;
      }
    }
    prev = m;
  }
  EXPECT_EQ(changes_rates, 499);
  EXPECT_EQ(changes_att, 199);
}

TEST(Sensors, AttitudeNoiseIsABodyFrameRotationOfItsStandardDeviation) {
  // GIVEN attitude noise sigma at a true attitude with psi near pi (where Euler angles wrap)
  SensorConfig c;
  const Eigen::Vector3d sigma(0.002, 0.004, 0.001);
  c.channel[kSensorAttitude].noise = sigma;
  auto s = Make(c);
  State x;
  x.euler << 0.3, -0.4, 3.1405;
  const Eigen::Matrix3d r_true = RotationFromEuler(x.euler);
  const int n = 100000;
  std::vector<std::vector<double>> d(3);
  for (long long k = 0; k < n; ++k) {
    const State m = s->Measure(k, k * kDt, x);
    // THEN the measured angles stay next to the true ones (no 2 pi jump of psi) ...
    ASSERT_LT((m.euler - x.euler).cwiseAbs().maxCoeff(), 0.05) << k;
    // ... and R_true^T R_meas = Exp(n) with n ~ N(0, sigma^2) per body axis
    const Eigen::AngleAxisd aa(r_true.transpose() * RotationFromEuler(m.euler));
    const Eigen::Vector3d rv = aa.angle() * aa.axis();
    for (int i = 0; i < 3; ++i) d[i].push_back(rv[i]);
  }
  for (int i = 0; i < 3; ++i) {
    const Stats st = Of(d[i]);
    EXPECT_NEAR(st.mean, 0.0, 5 * sigma[i] / std::sqrt(n)) << i;
    EXPECT_NEAR(st.std / sigma[i], 1.0, 5 / std::sqrt(2.0 * (n - 1))) << i;
  }
}

std::vector<State> Measured(const SensorConfig& c, int steps) {
  auto s = Make(c);
  std::vector<State> out;
  for (long long k = 0; k < steps; ++k) out.push_back(s->Measure(k, k * kDt, Truth(k)));
  return out;
}

bool SameBytes(const std::vector<State>& a, const std::vector<State>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(State)) == 0;
}

TEST(Sensors, SameSeedSameBytesOnAnyThreadDifferentSeedDifferent) {
  SensorConfig c;
  ASSERT_TRUE(SensorPreset("mocap_imu", &c));
  c.seed = 42;
  const std::vector<State> serial = Measured(c, 5000);
  EXPECT_TRUE(SameBytes(serial, Measured(c, 5000)));
  // Reset replays the same draws
  auto s = Make(c);
  for (long long k = 0; k < 100; ++k) s->Measure(k, k * kDt, Truth(k));
  s->Reset();
  std::vector<State> replay;
  for (long long k = 0; k < 5000; ++k) replay.push_back(s->Measure(k, k * kDt, Truth(k)));
  EXPECT_TRUE(SameBytes(serial, replay));
  // two threads, one sensor each
  std::vector<State> t1, t2;
  std::thread a([&] { t1 = Measured(c, 5000); }), b([&] { t2 = Measured(c, 5000); });
  a.join();
  b.join();
  EXPECT_TRUE(SameBytes(serial, t1));
  EXPECT_TRUE(SameBytes(serial, t2));
  c.seed = 43;
  EXPECT_FALSE(SameBytes(serial, Measured(c, 5000)));
}

TEST(Sensors, AChannelsDrawsDoNotDependOnTheOtherChannels) {
  SensorConfig a;
  a.channel[kSensorRates].noise.setConstant(0.01);
  SensorConfig b = a;
  b.channel[kSensorPosition].noise.setConstant(0.003);
  b.channel[kSensorVelocity].rate = 100;
  const std::vector<State> ra = Measured(a, 1000), rb = Measured(b, 1000);
  for (int k = 0; k < 1000; ++k) ASSERT_EQ(ra[k].w_B, rb[k].w_B) << k;
}

TEST(Sensors, MeasureIsCalledStepByStep) {
  auto s = Make(SensorConfig{});
  const State m0 = s->Measure(0, 0.0, Truth(0));
  EXPECT_EQ(s->Measure(0, 0.0, Truth(0)).p_W, m0.p_W);  // again at k: the same reading
  s->Measure(1, kDt, Truth(1));
  EXPECT_THROW(s->Measure(3, 3 * kDt, Truth(3)), std::logic_error);
}

TEST(Sensors, ThePresetFliesAtTheUsualSteps) {
  SensorConfig c;
  ASSERT_TRUE(SensorPreset("mocap_imu", &c));
  EXPECT_FALSE(c.Perfect());
  EXPECT_EQ(ValidateSensorConfig(c, 1e-3), "");
  EXPECT_EQ(ValidateSensorConfig(c, 5e-4), "");
  // the cited numbers (docs/sensors.md): RotorPy's motion-capture densities at 100 Hz,
  // sigma = density * sqrt(rate / 2); the BMI088 gyro density at 1 kHz
  EXPECT_DOUBLE_EQ(c.channel[kSensorPosition].noise.x(), 0.0005 * std::sqrt(50.0));
  EXPECT_DOUBLE_EQ(c.channel[kSensorRates].noise.x(),
                   0.014 * 3.14159265358979323846 / 180 * std::sqrt(500.0));
  SensorConfig p;
  ASSERT_TRUE(SensorPreset("perfect", &p));
  EXPECT_TRUE(p.Perfect());
  EXPECT_FALSE(SensorPreset("vicon", &p));
}

// Every number of the mocap_imu preset, channel by channel, against its source (docs/sensors.md):
// motion capture (position, velocity, attitude) at 100 Hz with 5 ms latency and RotorPy's
// noise densities 0.0005 m, 0.005 m/s, 0.0005 rad per sqrt(Hz) as sigma = density sqrt(rate / 2)
// (3.54 mm, 35.4 mm/s, 3.54 mrad); the BMI088 gyro at 1 kHz without latency, 0.014 deg/s/sqrt(Hz)
// (5.46 mrad/s) and PX4 SITL's gyro random walk 2 * 4 / 3600 deg/s/sqrt(s) (3.88e-5 rad/s/sqrt(s));
// no constant bias, and no walk on the motion-capture channels. The same on the three axes. The
// formulas are the sources'; 1e-15 relative is rounding. (Before: only the position and gyro
// sigmas were pinned, so an attitude sigma of 5 mrad passed the suite.)
TEST(Sensors, ThePresetPinsEveryChannelsRateLatencyNoiseAndWalk) {
  SensorConfig c;
  ASSERT_TRUE(SensorPreset("mocap_imu", &c));
  const double deg = 3.14159265358979323846 / 180.0;
  struct Expect {
    int channel;
    double rate, latency, sigma, walk;
  };
  const Expect expect[] = {
      {kSensorPosition, 100.0, 0.005, 0.0005 * std::sqrt(100.0 / 2), 0.0},
      {kSensorVelocity, 100.0, 0.005, 0.005 * std::sqrt(100.0 / 2), 0.0},
      {kSensorAttitude, 100.0, 0.005, 0.0005 * std::sqrt(100.0 / 2), 0.0},
      {kSensorRates, 1000.0, 0.0, 0.014 * deg * std::sqrt(1000.0 / 2), 2.0 * 4.0 / 3600.0 * deg},
  };
  for (const Expect& e : expect) {
    SCOPED_TRACE(SensorChannelName(e.channel));
    const SensorChannel& ch = c.channel[e.channel];
    EXPECT_EQ(ch.rate, e.rate);
    EXPECT_NEAR(ch.latency, e.latency, 1e-15);
    for (int i = 0; i < 3; ++i) {
      EXPECT_NEAR(ch.noise[i], e.sigma, 1e-15 * e.sigma) << "axis " << i;
      EXPECT_NEAR(ch.random_walk[i], e.walk, 1e-15 * e.walk) << "axis " << i;
      EXPECT_EQ(ch.bias[i], 0.0) << "axis " << i;
    }
  }
  // the numbers docs/sensors.md quotes
  EXPECT_NEAR(c.channel[kSensorAttitude].noise.x(), 3.54e-3, 0.005e-3);
  EXPECT_NEAR(c.channel[kSensorVelocity].noise.x(), 35.4e-3, 0.05e-3);
  EXPECT_NEAR(c.channel[kSensorRates].random_walk.x(), 3.88e-5, 0.005e-5);
}

TEST(Sensors, BadConfigurationsAreRefusedNamingChannelAndField) {
  auto refused = [](void (*edit)(SensorConfig*), const std::string& field) {
    SensorConfig c;
    edit(&c);
    const std::string e = ValidateSensorConfig(c, kDt);
    EXPECT_EQ(e.rfind(field + ": ", 0), 0u) << e;
    std::string error;
    EXPECT_FALSE(MeasuredStateSensor::Create(c, kDt, &error));
    EXPECT_EQ(error, e);
  };
  refused([](SensorConfig* c) { c->channel[0].rate = 300; }, "position.rate");  // 3.33 steps
  refused([](SensorConfig* c) { c->channel[1].rate = 2000; }, "velocity.rate");  // > 1/dt
  refused([](SensorConfig* c) { c->channel[1].rate = -1; }, "velocity.rate");
  refused([](SensorConfig* c) { c->channel[2].latency = 0.0025; }, "attitude.latency");
  refused([](SensorConfig* c) { c->channel[2].latency = 2.0; }, "attitude.latency");
  refused([](SensorConfig* c) { c->channel[3].noise.y() = -0.1; }, "rates.noise");
  refused([](SensorConfig* c) { c->channel[3].random_walk.z() = -1; }, "rates.random_walk");
  refused([](SensorConfig* c) { c->channel[3].bias.x() = NAN; }, "rates.bias");
  refused([](SensorConfig* c) { c->channel[0].noise.x() = INFINITY; }, "position.noise");
  // the memory of a latency: 0.2 s at 1/dt is 200 samples (fine), at dt = 1e-6 it is 2e5
  SensorConfig c;
  c.channel[0].latency = 0.2;
  EXPECT_EQ(ValidateSensorConfig(c, kDt), "");
  EXPECT_EQ(ValidateSensorConfig(c, 1e-6).rfind("position.latency: ", 0), 0u);
}

}  // namespace
}  // namespace quadsim
