// The raw sensors and the estimators (controller/estimation/, docs/sensors.md "Raw sensors and
// estimators") against independent references: the accelerometer against closed forms (rest,
// free fall, a steady coordinated turn), both estimators against the analytic thesis circle,
// the EKF's covariance and gain against the discrete Riccati solution (a structured doubling
// algorithm written here, not the filter's recursion), its consistency (NEES over 50 seeds
// against the chi-square band), bias estimation, replay of delayed measurements and gating.
#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "controller/estimation/complementary.h"
#include "controller/estimation/ekf.h"
#include "controller/estimation/estimator.h"
#include "controller/estimation/raw_sensors.h"
#include "controller/trajectory/trajectories.h"

namespace quadsim {
namespace {

constexpr double kDt = 1e-3;
constexpr double kG = 9.81;
constexpr double kPi = 3.14159265358979323846;

// A rig with every noise, bias, walk and latency set to zero (rates kept), and the biases
// known to be zero (bias_sigma 0: the estimators' prior is exact too).
RawSensorConfig Exact(const std::string& rig) {
  RawSensorConfig c;
  EXPECT_TRUE(RawRig(rig, &c)) << rig;
  for (RawChannel& ch : c.channel) {
    ch.sensor.noise.setZero();
    ch.sensor.bias.setZero();
    ch.sensor.random_walk.setZero();
    ch.sensor.latency = 0;
    ch.bias_sigma.setZero();
  }
  return c;
}

std::unique_ptr<RawSensors> MakeRaw(const RawSensorConfig& c) {
  std::string error;
  auto s = RawSensors::Create(c, kDt, &error);
  EXPECT_TRUE(s) << error;
  return s;
}

// Steps k = 0 .. last of a vehicle held at x: every raw sample of each step into `estimator`.
void HoldAt(const State& x, long long last, RawSensors* raw, Estimator* estimator) {
  std::vector<RawSample> out;
  for (long long k = 0; k <= last; ++k) {
    out.clear();
    raw->Sample(k, x, &out);
    for (const RawSample& s : out) estimator->Add(s);
  }
}

// The thesis circle (CircleTrajectory's defaults: centre (0, 0.5), radius 0.5 m, 40 s, z 3 m)
// flown exactly: position and velocity of the reference, the attitude whose body z is along
// the specific force a - g_W with heading psi_ref (a differentially flat quadrotor's), rates by
// a central difference (only compared with a stated tolerance).
State CircleAttitude(const Reference& r) {
  const Eigen::Vector3d z = (r.a + Eigen::Vector3d(0, 0, kG)).normalized();
  const Eigen::Vector3d xc(std::cos(r.psi), std::sin(r.psi), 0);
  const Eigen::Vector3d y = z.cross(xc).normalized();
  Eigen::Matrix3d R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  State x;
  x.p_W = r.p;
  x.v_W = r.v;
  x.euler = EulerFromRotation(R);
  return x;
}
State CircleTruth(double t) {
  static const CircleTrajectory circle;
  State x = CircleAttitude(circle.At(t));
  const double h = 1e-5;
  const Eigen::Matrix3d r0 = RotationFromEuler(CircleAttitude(circle.At(t - h)).euler);
  const Eigen::Matrix3d r1 = RotationFromEuler(CircleAttitude(circle.At(t + h)).euler);
  x.w_B = LogSo3(r0.transpose() * r1) / (2 * h);
  return x;
}

double AttitudeError(const Eigen::Vector3d& euler_est, const Eigen::Vector3d& euler_true) {
  return LogSo3(RotationFromEuler(euler_est).transpose() * RotationFromEuler(euler_true)).norm();
}

// ---- the accelerometer

TEST(RawSensors, AccelerometerReadsPlusGUpwardsAtRestAndLevel) {
  // GIVEN an exact IMU on a vehicle at rest, level, and at rest tilted
  for (const Eigen::Vector3d& euler : {Eigen::Vector3d(0, 0, 0.3), Eigen::Vector3d(0.4, -0.2, 1)}) {
    auto raw = MakeRaw(Exact("pose_imu"));
    State x;
    x.p_W << 1, 2, 3;
    x.euler = euler;
    std::vector<RawSample> out;
    int imu = 0;
    for (long long k = 0; k <= 50; ++k) {
      out.clear();
      raw->Sample(k, x, &out);
      for (const RawSample& s : out) {
        if (s.channel != kRawAccel) continue;
        ++imu;
        // THEN it reads R_WB^T (0, 0, g): (0, 0, +g) when level, to rounding (1e-12)
        const Eigen::Vector3d f = RotationFromEuler(euler).transpose() * Eigen::Vector3d(0, 0, kG);
        EXPECT_LT((s.value - f).norm(), 1e-12) << k;
        EXPECT_LT(s.rate.norm(), 1e-12) << k;
        if (euler.head<2>().isZero()) {
          EXPECT_NEAR(s.value.z(), kG, 1e-12);
          EXPECT_NEAR(s.value.head<2>().norm(), 0.0, 1e-12);
        }
      }
    }
    EXPECT_EQ(imu, 50);  // one per step from k = 1 (the first interval ends at dt)
  }
}

TEST(RawSensors, AccelerometerReadsZeroInFreeFall) {
  // GIVEN a vehicle thrown sideways and falling, tilted and turning at a constant rate
  auto raw = MakeRaw(Exact("pose_imu"));
  std::vector<RawSample> out;
  const Eigen::Vector3d v0(2, -1, 3), w(0.3, -0.2, 0.5);
  for (long long k = 0; k <= 1000; ++k) {
    const double t = k * kDt;
    State x;
    x.v_W = v0 + Eigen::Vector3d(0, 0, -kG * t);
    x.p_W = v0 * t + Eigen::Vector3d(0, 0, -0.5 * kG * t * t);
    x.euler = EulerFromRotation(RotationFromEuler(Eigen::Vector3d(0.2, 0.1, 0)) * ExpSo3(w * t));
    out.clear();
    raw->Sample(k, x, &out);
    for (const RawSample& s : out) {
      if (s.channel != kRawAccel) continue;
      // THEN the specific force is 0: (v_k - v_{k-1}) / dt - g_W cancels to the rounding of
      // |v| <= 10 m/s over dt, 2 ulp(10) / 1e-3 s = 3.6e-12 m/s^2 (bound 1e-11)
      EXPECT_LT(s.value.norm(), 1e-11) << k;
      // and the gyro the constant body rate (the rotation per step is exact)
      EXPECT_LT((s.rate - w).norm(), 1e-9) << k;
    }
  }
}

TEST(RawSensors, AccelerometerMatchesTheCoordinatedTurnClosedForm) {
  // GIVEN a steady coordinated turn: speed V on radius r, heading along the velocity, banked so
  // that body z is along the specific force (no sideslip): phi = -atan(a_c / g), a_c = V^2 / r
  const double V = 5, r = 10, omega = V / r, ac = V * V / r;
  const double phi = -std::atan(ac / kG);
  auto raw = MakeRaw(Exact("pose_imu"));
  std::vector<RawSample> out;
  int n = 0;
  for (long long k = 0; k <= 2000; ++k) {
    const double t = k * kDt, th = omega * t;
    State x;
    x.p_W << r * std::cos(th), r * std::sin(th), 5;
    x.v_W << -V * std::sin(th), V * std::cos(th), 0;
    x.euler = EulerFromRotation(
        (Eigen::AngleAxisd(th + kPi / 2, Eigen::Vector3d::UnitZ()) *
         Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX()))
            .toRotationMatrix());
    out.clear();
    raw->Sample(k, x, &out);
    for (const RawSample& s : out) {
      if (s.channel != kRawAccel) continue;
      ++n;
      // THEN the continuous closed form f_B = (0, 0, sqrt(g^2 + a_c^2)) holds to the
      // sampling's own error: the mean acceleration over dt is a_c sinc(omega dt / 2), off by
      // a_c (omega dt)^2 / 24 = 2.6e-8 m/s^2 (bound: that + 1e-10 of rounding);
      const double sinc = std::sin(omega * kDt / 2) / (omega * kDt / 2);
      EXPECT_LT((s.value - Eigen::Vector3d(0, 0, std::hypot(kG, ac))).norm(),
                ac * std::pow(omega * kDt, 2) / 24 + 1e-10)
          << k;
      // and the sampled closed form R_x(phi)^T (0, a_c sinc, g) to rounding (1e-10)
      const Eigen::Vector3d f = Eigen::AngleAxisd(phi, Eigen::Vector3d::UnitX())
                                    .toRotationMatrix()
                                    .transpose() *
                                Eigen::Vector3d(0, ac * sinc, kG);
      EXPECT_LT((s.value - f).norm(), 1e-10) << k;
      // the gyro: omega about world z, in the body frame omega (0, sin phi, cos phi)
      EXPECT_LT((s.rate - omega * Eigen::Vector3d(0, std::sin(phi), std::cos(phi))).norm(),
                1e-10)
          << k;
    }
  }
  EXPECT_EQ(n, 2000);
}

TEST(RawSensors, ScaleAndMisalignmentAreAppliedToTheSpecificForce) {
  RawSensorConfig c = Exact("pose_imu");
  c.accel_scale << 0.01, -0.02, 0.03;
  c.accel_misalignment << 0, 0, 0.01;
  auto raw = MakeRaw(c);
  std::vector<RawSample> out;
  State x;
  x.euler << 0.3, 0, 0;
  raw->Sample(0, x, &out);
  out.clear();
  raw->Sample(1, x, &out);
  ASSERT_EQ(out.size(), 1u);  // the IMU sample of [0, dt]
  ASSERT_EQ(out[0].channel, kRawAccel);
  const Eigen::Vector3d f = RotationFromEuler(x.euler).transpose() * Eigen::Vector3d(0, 0, kG);
  const Eigen::Vector3d expect =
      Eigen::Vector3d(1.01, 0.98, 1.03).asDiagonal() * (ExpSo3(c.accel_misalignment).transpose() * f);
  EXPECT_LT((out[0].value - expect).norm(), 1e-12);
}

TEST(RawSensors, RefusalsNameTheChannelAndField) {
  RawSensorConfig c;
  ASSERT_TRUE(RawRig("pose_imu", &c));
  std::string e;
  RawSensorConfig bad = c;
  bad.channel[kRawMocapPosition].sensor.rate = 300;  // 3.33 IMU periods
  EXPECT_EQ(RawSensors::Create(bad, kDt, &e), nullptr);
  EXPECT_NE(e.find("mocap_position.rate"), std::string::npos) << e;
  bad = c;
  bad.channel[kRawGyro].sensor.latency = 0.002;
  EXPECT_EQ(RawSensors::Create(bad, kDt, &e), nullptr);
  EXPECT_NE(e.find("gyro.latency"), std::string::npos) << e;
  bad = c;
  bad.channel[kRawMocapPosition].enabled = false;
  EXPECT_EQ(RawSensors::Create(bad, kDt, &e), nullptr);
  EXPECT_NE(e.find("position source"), std::string::npos) << e;
  bad = c;
  bad.channel[kRawAccel].bias_sigma[1] = -1;
  EXPECT_EQ(RawSensors::Create(bad, kDt, &e), nullptr);
  EXPECT_NE(e.find("accel.bias_sigma"), std::string::npos) << e;
  EXPECT_FALSE(RawRig("mocap_imu", &c));  // the measured-state preset is not a rig
}

TEST(RawSensors, SameSeedSameSamplesLatencyDoesNotChangeTheDraws) {
  RawSensorConfig a;
  ASSERT_TRUE(RawRig("gnss_imu", &a));
  a.seed = 7;
  RawSensorConfig b = a;
  b.channel[kRawGnssPosition].sensor.latency = 0;
  auto ra = MakeRaw(a), rb = MakeRaw(b), ra2 = MakeRaw(a);
  std::vector<RawSample> sa, sb, sa2;
  for (long long k = 0; k < 3000; ++k) {
    const State x = CircleTruth(k * kDt);
    ra->Sample(k, x, &sa);
    rb->Sample(k, x, &sb);
    ra2->Sample(k, x, &sa2);
  }
  ASSERT_EQ(sa.size(), sa2.size());
  for (size_t i = 0; i < sa.size(); ++i) ASSERT_EQ(sa[i].value, sa2[i].value) << i;
  // the GNSS position samples are the same draws, delivered 100 steps later without latency
  std::vector<RawSample> pa, pb;
  for (const auto& s : sa) if (s.channel == kRawGnssPosition) pa.push_back(s);
  for (const auto& s : sb) if (s.channel == kRawGnssPosition) pb.push_back(s);
  ASSERT_EQ(pa.size() + 1, pb.size());  // the last one is still in flight with latency
  for (size_t i = 0; i < pa.size(); ++i) {
    EXPECT_EQ(pa[i].k, pb[i].k);
    EXPECT_EQ(pa[i].value, pb[i].value);
  }
}

// ---- the estimators

// Flies `sensor` over the truth for `steps` steps, returning the largest errors seen.
struct Errors {
  double p = 0, v = 0, att = 0, rate = 0;
};
Errors Track(EstimatedStateSensor* sensor, long long steps) {
  Errors e;
  sensor->Reset();
  State prev;
  for (long long k = 0; k <= steps; ++k) {
    const State x = CircleTruth(k * kDt);
    const State m = sensor->Measure(k, k * kDt, x);
    e.p = std::max(e.p, (m.p_W - x.p_W).norm());
    e.v = std::max(e.v, (m.v_W - x.v_W).norm());
    e.att = std::max(e.att, AttitudeError(m.euler, x.euler));
    if (k > 0) {
      // the gyro measures the mean rate over the step: compare with the truth's
      const Eigen::Vector3d mean = LogSo3(RotationFromEuler(prev.euler).transpose() *
                                          RotationFromEuler(x.euler)) / kDt;
      e.rate = std::max(e.rate, (m.w_B - mean).norm());
    }
    prev = x;
  }
  return e;
}

TEST(Estimators, TrackTheThesisCircleExactlyWithExactSensors) {
  // GIVEN exact sensors (no noise, bias or latency) and the exact initial state, on the thesis
  // circle (50 s) flown exactly; THEN both estimators follow the truth to 1e-9 (what is left
  // is the strapdown integration's error over one mocap period, ~1e-13 m a step)
  struct Case {
    const char* rig;
    EstimatorKind kind;
  };
  for (const Case c : {Case{"pose_imu", EstimatorKind::kEkf},
                       Case{"pose_imu", EstimatorKind::kComplementary},
                       Case{"gnss_imu", EstimatorKind::kEkf}}) {
    std::string error;
    auto sensor = EstimatedStateSensor::Create(Exact(c.rig), c.kind, kDt, &error);
    ASSERT_TRUE(sensor) << error;
    const Errors e = Track(sensor.get(), 50000);
    SCOPED_TRACE(std::string(c.rig) + " " + EstimatorName(c.kind));
    std::printf("%s %s: max error p %.3g m, v %.3g m/s, attitude %.3g rad, rates %.3g rad/s\n",
                c.rig, EstimatorName(c.kind), e.p, e.v, e.att, e.rate);
    EXPECT_LT(e.p, 1e-9);
    EXPECT_LT(e.v, 1e-9);
    EXPECT_LT(e.att, 1e-9);
    EXPECT_LT(e.rate, 1e-9);
    EXPECT_EQ(sensor->estimator().gated(), 0);
  }
}

// A channel at rate 0 samples every plant step. GIVEN the pose_imu rig, exact, with every
// channel at rate 0, and the complementary filter started 0.1 rad off in roll at a level hover
// THEN the motion-capture attitude pulls it back: below 0.02 rad after 2 s (k_P = 2/s with the
// gyro-bias integral: a second-order loop, measured 0.0135). Its correction period was 0 when
// the IMU's rate was 0 too, so the error stayed 0.1 rad.
TEST(Complementary, ChannelsAtRateZeroStillCorrect) {
  RawSensorConfig c = Exact("pose_imu");
  for (int ch = 0; ch < kNumRawChannels; ++ch) c.channel[ch].sensor.rate = 0;
  auto raw = MakeRaw(c);
  ASSERT_TRUE(raw);
  ComplementaryFilter f(ComplementaryConfigFor(*raw));
  State hover, start;
  hover.p_W << 0, 0, 1;
  start = hover;
  start.euler.x() = 0.1;
  f.Reset(start, 0);
  HoldAt(hover, 2000, raw.get(), &f);
  EXPECT_LT(std::abs(f.Estimate().euler.x()), 0.02);
}

// The discrete algebraic Riccati equation of the filter, X = F X F^T - F X H^T (H X H^T +
// R)^-1 H X F^T + Q, by the structured doubling algorithm (Chu, Fan, Lin & Wang 2004): with
// A0 = F^T, G0 = H^T R^-1 H, H0 = Q, iterate A' = A (I + G H)^-1 A, G' = G + A (I + G H)^-1 G
// A^T, H' = H + A^T H (I + G H)^-1 A; H -> X (the steady prior covariance).
Eigen::Matrix2d Dare(const Eigen::Matrix2d& F, const Eigen::RowVector2d& H, double R,
                     const Eigen::Matrix2d& Q) {
  Eigen::Matrix2d A = F.transpose(), G = H.transpose() * H / R, X = Q;
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  for (int i = 0; i < 60; ++i) {
    const Eigen::Matrix2d W = (I + G * X).inverse();
    const Eigen::Matrix2d A1 = A * W * A, G1 = G + A * W * G * A.transpose(),
                          X1 = X + A.transpose() * X * W * A;
    A = A1;
    G = G1;
    X = X1;
  }
  return X;
}

TEST(Ekf, OneDecoupledAxisConvergesToTheDiscreteRiccatiSolution) {
  // GIVEN the EKF level at hover with accelerometer noise s_a per IMU sample (1 kHz) and
  // position updates of sigma s_p every M = 10 samples, attitude and biases known exactly
  // (their covariance 0, no gyro noise or walks): the x axis is the 2-state filter
  // [p, v] with F1 = [1 T; 0 1], Q1 = s_a^2 [T^4/4 T^3/2; T^3/2 T^2], H = [1 0]
  const double T = kDt, sa = 0.05, sp = 0.01;
  const int M = 10;
  EkfConfig c;
  c.accel_noise.setConstant(sa);
  c.gyro_noise.setZero();
  c.initial_sigma.setZero();
  c.initial_sigma.head<6>().setConstant(1.0);
  c.measurement_sigma.fill(Eigen::Vector3d::Constant(sp));
  c.horizon = 2;
  Ekf ekf(c);
  State x0;
  ekf.Reset(x0, 0);
  Eigen::Matrix2d prior, post;
  for (long long k = 1; k <= 20000; ++k) {
    RawSample imu;
    imu.channel = kRawAccel;
    imu.k = k;
    imu.t = k * T;
    imu.interval = T;
    imu.value << 0, 0, kG;
    ekf.Add(imu);
    if (k % M == 0) {
      prior << ekf.covariance()(0, 0), ekf.covariance()(0, 3), ekf.covariance()(3, 0),
          ekf.covariance()(3, 3);
      RawSample pos;
      pos.channel = kRawMocapPosition;
      pos.k = k;
      pos.t = k * T;
      ekf.Add(pos);
      post << ekf.covariance()(0, 0), ekf.covariance()(0, 3), ekf.covariance()(3, 0),
          ekf.covariance()(3, 3);
    }
  }
  // the same system over one measurement period, built here: F = F1^M, Q = sum F1^i Q1 F1^iT
  Eigen::Matrix2d F1, Q1;
  F1 << 1, T, 0, 1;
  Q1 << std::pow(T, 4) / 4, std::pow(T, 3) / 2, std::pow(T, 3) / 2, T * T;
  Q1 *= sa * sa;
  Eigen::Matrix2d F = Eigen::Matrix2d::Identity(), Q = Eigen::Matrix2d::Zero();
  for (int i = 0; i < M; ++i) {
    Q = F1 * Q * F1.transpose() + Q1;
    F = F1 * F;
  }
  const Eigen::RowVector2d H(1, 0);
  const Eigen::Matrix2d X = Dare(F, H, sp * sp, Q);
  const Eigen::Vector2d K = X * H.transpose() / (H * X * H.transpose() + sp * sp);
  const Eigen::Matrix2d Xpost = (Eigen::Matrix2d::Identity() - K * H) * X;
  // THEN after 20 s (2000 updates; the error of the recursion contracts by ~0.9 per update)
  // the prior and posterior covariance and the gain K = (P- - P+)[:, 0] / P-(0, 0) equal the
  // Riccati solution to 1e-9 relative (rounding of a contracting recursion)
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      EXPECT_NEAR(prior(i, j) / X(i, j), 1.0, 1e-9) << i << j;
      EXPECT_NEAR(post(i, j) / Xpost(i, j), 1.0, 1e-9) << i << j;
    }
  }
  const Eigen::Vector2d k_filter = (prior - post).col(0) / prior(0, 0);
  EXPECT_NEAR(k_filter[0] / K[0], 1.0, 1e-9);
  EXPECT_NEAR(k_filter[1] / K[1], 1.0, 1e-9);
}

// The error state of the EKF against the truth: [dp, dv, dtheta, db_a, db_g] (15).
Eigen::Matrix<double, 15, 1> ErrorState(const Ekf& ekf, const State& x, const RawSensors& raw) {
  Eigen::Matrix<double, 15, 1> e;
  const State m = ekf.Estimate();
  e.segment<3>(0) = x.p_W - m.p_W;
  e.segment<3>(3) = x.v_W - m.v_W;
  e.segment<3>(6) = LogSo3(ekf.attitude().transpose() * RotationFromEuler(x.euler));
  e.segment<3>(9) = raw.bias(kRawAccel) - ekf.accel_bias();
  e.segment<3>(12) = raw.bias(kRawGyro) - ekf.gyro_bias();
  return e;
}

// Wilson-Hilferty: the chi-square quantile for n degrees of freedom at the standard normal
// quantile z (relative error below 1e-4 for n in the hundreds).
double ChiSquareWh(double n, double z) {
  const double a = 2.0 / (9.0 * n);
  return n * std::pow(1 - a + z * std::sqrt(a), 3);
}

TEST(Ekf, NeesOverFiftySeedsLiesInTheChiSquareBand) {
  // GIVEN the pose_imu rig with its datasheet noise and walks, each seed's IMU biases drawn
  // from the rig's bias_sigma and the filter's initial error from its initial covariance, on
  // the thesis circle for 10 s
  const int seeds = 50, n = 15;
  const long long steps = 10000;
  double sum = 0;
  long long count = 0;
  for (int seed = 1; seed <= seeds; ++seed) {
    RawSensorConfig c;
    ASSERT_TRUE(RawRig("pose_imu", &c));
    c.seed = seed;
    GaussianStream draw(seed, 9001);
    for (int ch : {kRawAccel, kRawGyro}) {
      for (int i = 0; i < 3; ++i) {
        c.channel[ch].sensor.bias[i] = c.channel[ch].bias_sigma[i] * draw.Next();
      }
    }
    auto raw = MakeRaw(c);
    const EkfConfig ec = EkfConfigFor(*raw);
    Ekf ekf(ec);
    State x0 = CircleTruth(0), start = x0;
    for (int i = 0; i < 3; ++i) {
      start.p_W[i] += ec.initial_sigma[i] * draw.Next();
      start.v_W[i] += ec.initial_sigma[3 + i] * draw.Next();
    }
    Eigen::Vector3d dtheta;
    for (int i = 0; i < 3; ++i) dtheta[i] = ec.initial_sigma[6 + i] * draw.Next();
    // R_true = R_est Exp(dtheta): R_est = R_true Exp(-dtheta)
    start.euler = EulerFromRotation(RotationFromEuler(x0.euler) * ExpSo3(-dtheta));
    ekf.Reset(start, 0);
    std::vector<RawSample> out;
    for (long long k = 0; k <= steps; ++k) {
      const State x = CircleTruth(k * kDt);
      out.clear();
      raw->Sample(k, x, &out);
      for (const RawSample& s : out) ekf.Add(s);
      const Eigen::Matrix<double, 15, 1> e = ErrorState(ekf, x, *raw);
      const Eigen::Matrix<double, 15, 15> P = ekf.covariance().topLeftCorner<15, 15>();
      sum += e.dot(P.ldlt().solve(e));
      ++count;
    }
  }
  // THEN the NEES averaged over seeds and time lies in the two-sided 95 % band of the mean of
  // `seeds` independent chi-square(n) variables: [chi2_{N n}(0.025), chi2_{N n}(0.975)] / N.
  // The band is exact for one instant; averaging over time (correlated instants) can only
  // narrow the spread, so a consistent filter stays inside it and a biased one leaves it.
  const double nees = sum / count;
  const double lo = ChiSquareWh(seeds * n, -1.959964) / seeds;
  const double hi = ChiSquareWh(seeds * n, 1.959964) / seeds;
  EXPECT_GT(nees, lo);
  EXPECT_LT(nees, hi);
  RecordProperty("mean_nees", std::to_string(nees));
  std::printf("mean NEES %.4f, band [%.4f, %.4f] (dimension %d, %d seeds)\n", nees, lo, hi, n,
              seeds);
}

TEST(Ekf, ConstantImuBiasesAreEstimatedWithinThreeSigmaAfterTwentySecondsOfHover) {
  // GIVEN the pose_imu rig with constant biases (no walk) on a hovering vehicle
  RawSensorConfig c;
  ASSERT_TRUE(RawRig("pose_imu", &c));
  c.channel[kRawAccel].sensor.random_walk.setZero();
  c.channel[kRawGyro].sensor.random_walk.setZero();
  const Eigen::Vector3d ba(0.1, -0.15, 0.2), bg(0.01, -0.02, 0.015);
  c.channel[kRawAccel].sensor.bias = ba;
  c.channel[kRawGyro].sensor.bias = bg;
  auto raw = MakeRaw(c);
  Ekf ekf(EkfConfigFor(*raw));
  State hover;
  hover.p_W << 0, 0, 1;
  hover.euler << 0, 0, 0.5;
  ekf.Reset(hover, 0);
  HoldAt(hover, 20000, raw.get(), &ekf);
  // THEN each bias is within 3 sigma of the truth, and sigma has shrunk below a third of the
  // bias (learnt, not just covered by the prior)
  const Vector16d sigma = ekf.Sigma();
  for (int i = 0; i < 3; ++i) {
    EXPECT_LT(std::abs(ekf.accel_bias()[i] - ba[i]), 3 * sigma[9 + i]) << i;
    EXPECT_LT(std::abs(ekf.gyro_bias()[i] - bg[i]), 3 * sigma[12 + i]) << i;
    EXPECT_LT(sigma[9 + i], std::abs(ba[i]) / 3) << i;
    EXPECT_LT(sigma[12 + i], std::abs(bg[i]) / 3) << i;
  }
}

TEST(Ekf, AnExactStartAtRestKeepsTheVelocityThroughTheFirstPoses) {
  // GIVEN the pose_imu rig with its datasheet noise (and 5 ms latency), a vehicle at rest,
  // level (the accelerometer reads +g), and the filter started at that true state, as
  // EstimatedStateSensor starts it
  double worst = 0, worst_sigma = 0;
  for (int seed = 1; seed <= 20; ++seed) {
    RawSensorConfig c;
    ASSERT_TRUE(RawRig("pose_imu", &c));
    c.seed = seed;
    auto raw = MakeRaw(c);
    Ekf ekf(EkfConfigFor(*raw));
    State rest;
    rest.euler << 0, 0, 0.5;
    ekf.Reset(rest, 0);
    std::vector<RawSample> out;
    for (long long k = 0; k <= 200; ++k) {
      out.clear();
      raw->Sample(k, rest, &out);
      for (const RawSample& s : out) ekf.Add(s);
      worst = std::max(worst, ekf.Estimate().v_W.norm());
      worst_sigma = std::max(worst_sigma, ekf.Sigma().segment<3>(3).maxCoeff());
    }
  }
  std::printf("first 0.2 s at rest, 20 seeds: max |v error| %.4g m/s, max sigma_v %.4g m/s\n",
              worst, worst_sigma);
  // THEN over the first 0.2 s (20 poses) the velocity stays within 0.1 m/s of 0 and its sigma
  // below 0.05 m/s: the start is exact, so what can enter v is the accelerometer's power-on
  // bias prior (20 mg = 0.196 m/s^2 per axis, 0.039 m/s after 0.2 s at 1 sigma; the norm of
  // three axes, worst of 20 seeds, ~2.5 sigma: 0.1), the motion capture pinning the position.
  // (Measured: 0.055 m/s, sigma 0.022 m/s. With a prior that claimed the velocity unknown,
  // sqrt(2) x 3.54 mm x 100 Hz = 0.5 m/s as if two poses were differenced, the first poses'
  // noise went into v: 0.55 m/s, sigma 0.5 m/s.)
  EXPECT_LT(worst, 0.1);
  EXPECT_LT(worst_sigma, 0.05);
}

TEST(Ekf, ALateMeasurementFusedAtItsTimeGivesTheLatencyFreeEstimate) {
  // GIVEN the pose_imu rig (noise on) with its 5 ms motion-capture latency and the same rig
  // without latency (the same draws), on the circle
  RawSensorConfig late;
  ASSERT_TRUE(RawRig("pose_imu", &late));
  RawSensorConfig now = late;
  now.channel[kRawMocapPosition].sensor.latency = 0;
  now.channel[kRawMocapAttitude].sensor.latency = 0;
  std::string error;
  auto a = EstimatedStateSensor::Create(late, EstimatorKind::kEkf, kDt, &error);
  auto b = EstimatedStateSensor::Create(now, EstimatorKind::kEkf, kDt, &error);
  ASSERT_TRUE(a && b) << error;
  a->Reset();
  b->Reset();
  double same = 0, differ = 0;
  for (long long k = 0; k <= 5000; ++k) {
    const State x = CircleTruth(k * kDt);
    const State ma = a->Measure(k, k * kDt, x), mb = b->Measure(k, k * kDt, x);
    const double d = (ma.p_W - mb.p_W).norm() + (ma.v_W - mb.v_W).norm() +
                     (ma.euler - mb.euler).norm() + (ma.w_B - mb.w_B).norm() +
                     (a->estimator().Sigma() - b->estimator().Sigma()).norm();
    // THEN once the late sample has arrived (5 .. 9 steps after each 10-step mocap instant)
    // both have fused the same samples and agree to 1e-12; before (0 .. 4) they differ
    if (k >= 10 && k % 10 >= 5) same = std::max(same, d);
    if (k >= 10 && k % 10 < 5) differ = std::max(differ, d);
  }
  EXPECT_LT(same, 1e-12);
  EXPECT_GT(differ, 1e-6);
}

TEST(Ekf, AFiveMetreMocapOutlierIsGatedAndMovesTheEstimateByLessThanThreeSigma) {
  // GIVEN two EKFs on the same hover samples of the pose_imu rig, one of which receives a
  // motion-capture position 5 m off in x at t = 5 s
  RawSensorConfig c;
  ASSERT_TRUE(RawRig("pose_imu", &c));
  auto raw = MakeRaw(c);
  const EkfConfig ec = EkfConfigFor(*raw);
  EkfConfig no_gate = ec;
  no_gate.gate_probability = 1;
  Ekf clean(ec), hit(ec), ungated(no_gate);
  State hover;
  hover.p_W << 0, 0, 1;
  for (Ekf* e : {&clean, &hit, &ungated}) e->Reset(hover, 0);
  std::vector<RawSample> out;
  bool injected = false;
  for (long long k = 0; k <= 6000; ++k) {
    out.clear();
    raw->Sample(k, hover, &out);
    for (const RawSample& s : out) {
      clean.Add(s);
      RawSample bad = s;
      if (s.channel == kRawMocapPosition && s.k == 5000) {
        bad.value.x() += 5.0;
        injected = true;
      }
      hit.Add(bad);
      ungated.Add(bad);
    }
  }
  ASSERT_TRUE(injected);
  // THEN it is gated (one more than the clean filter gates: a sound sample exceeds the 0.9999
  // gate once in 10^4) and the estimate moved by less than 3 sigma (not at all)
  EXPECT_EQ(hit.gated(), clean.gated() + 1);
  const double moved = (hit.Estimate().p_W - clean.Estimate().p_W).norm();
  EXPECT_LT(moved, 3 * hit.Sigma()[0]);
  // while without the gate the same outlier drags the estimate far beyond it
  EXPECT_EQ(ungated.gated(), 0);
  EXPECT_LE(clean.gated(), 2);
  EXPECT_GT(std::abs(ungated.Estimate().p_W.x() - clean.Estimate().p_W.x()), 3 * hit.Sigma()[0]);
}

TEST(Ekf, ChiSquareQuantilesMatchTheirClosedForms) {
  // 1 dof: (Phi^-1((1 + p) / 2))^2; 2 dof: -2 ln(1 - p); 3 dof: the tabulated 7.8147 (0.95)
  EXPECT_NEAR(ChiSquareQuantile(1, 0.95), 1.959963984540054 * 1.959963984540054, 1e-9);
  EXPECT_NEAR(ChiSquareQuantile(2, 0.9999), -2 * std::log(1e-4), 1e-9);
  EXPECT_NEAR(ChiSquareQuantile(3, 0.95), 7.814727903251178, 1e-9);
  EXPECT_TRUE(std::isinf(ChiSquareQuantile(3, 1.0)));
}

TEST(Estimators, EstimatedSensorIsDeterministicAndRefusesStepsOutOfOrder) {
  RawSensorConfig c;
  ASSERT_TRUE(RawRig("gnss_imu", &c));
  std::string error;
  for (EstimatorKind kind : {EstimatorKind::kEkf, EstimatorKind::kComplementary}) {
    auto a = EstimatedStateSensor::Create(c, kind, kDt, &error);
    ASSERT_TRUE(a) << error;
    std::vector<State> first;
    for (int run = 0; run < 2; ++run) {
      a->Reset();
      for (long long k = 0; k <= 2000; ++k) {
        const State m = a->Measure(k, k * kDt, CircleTruth(k * kDt));
        if (run == 0) {
          first.push_back(m);
        } else {
          ASSERT_EQ(m.p_W, first[k].p_W) << k;
          ASSERT_EQ(m.euler, first[k].euler) << k;
        }
      }
    }
    EXPECT_THROW(a->Measure(5, 5 * kDt, State{}), std::logic_error);
  }
}

}  // namespace
}  // namespace quadsim
