#include "controller/estimation/ekf.h"

#include <algorithm>
#include <cmath>

namespace quadsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Vector3d Floor(const Eigen::Vector3d& s) { return s.cwiseMax(kEkfMinSigma); }

double ChiSquareCdf(int dof, double x) {
  if (x <= 0) return 0;
  switch (dof) {
    case 1:
      return std::erf(std::sqrt(x / 2));
    case 2:
      return 1 - std::exp(-x / 2);
    default:
      return std::erf(std::sqrt(x / 2)) - std::sqrt(2 * x / kPi) * std::exp(-x / 2);
  }
}

// Events in validity order: step, then the IMU sample before the measurements of its instant,
// then channel.
bool Before(const RawSample& a, const RawSample& b) {
  return a.k != b.k ? a.k < b.k : a.channel < b.channel;
}

}  // namespace

double ChiSquareQuantile(int dof, double p) {
  if (!(p < 1)) return INFINITY;  // no gate
  double lo = 0, hi = 1;
  while (ChiSquareCdf(dof, hi) < p) hi *= 2;
  for (int i = 0; i < 200 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquareCdf(dof, mid) < p ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

EkfConfig EkfConfigFor(const RawSensors& sensors) {
  const RawSensorConfig& c = sensors.config();
  auto noise = [&](int ch) { return c.channel[ch].sensor.noise; };
  EkfConfig e;
  e.gravity = c.gravity;
  e.accel_noise = Floor(noise(kRawAccel));
  e.gyro_noise = Floor(noise(kRawGyro));
  e.accel_walk = c.channel[kRawAccel].sensor.random_walk;
  e.gyro_walk = c.channel[kRawGyro].sensor.random_walk;
  e.baro_walk = c.channel[kRawBaro].enabled ? c.channel[kRawBaro].sensor.random_walk[0] : 0.0;
  for (int ch = 0; ch < kNumRawChannels; ++ch) e.measurement_sigma[ch] = Floor(noise(ch));
  Vector16d& s = e.initial_sigma;
  // The alignment is exact (Estimator::Reset starts the filter at the true initial state), so
  // the initial error of p, v and the attitude is 0: sigma kEkfMinSigma. A prior of a
  // measurement-based start (e.g. velocity from two poses differenced, sqrt(2) sigma_p f_p =
  // 0.5 m/s on pose_imu) would let the first poses' noise into v: 0.13-0.29 m/s at 20-40 ms
  // on circle_ekf, where the truth starts at rest (tests/controller/test_estimation.cc).
  s.head<9>().setConstant(kEkfMinSigma);
  s.segment<3>(9) = c.channel[kRawAccel].bias_sigma;
  s.segment<3>(12) = c.channel[kRawGyro].bias_sigma;
  s[15] = c.channel[kRawBaro].enabled ? c.channel[kRawBaro].bias_sigma[0] : 0.0;
  e.horizon = sensors.max_latency() + sensors.imu_period();
  return e;
}

Ekf::Ekf(const EkfConfig& config) : config_(config) {
  for (int m = 1; m <= 3; ++m) gate_[m] = ChiSquareQuantile(m, config.gate_probability);
  Reset(State{}, 0);
}

Eigen::Matrix<double, 16, 1> Ekf::Sigma() const { return now_.P.diagonal().cwiseSqrt(); }

void Ekf::Reset(const State& x0, long long k0) {
  (void)k0;
  now_ = Filter{};
  now_.p = x0.p_W;
  now_.v = x0.v_W;
  now_.R = RotationFromEuler(x0.euler);
  now_.rate = x0.w_B;
  now_.P = config_.initial_sigma.cwiseAbs2().asDiagonal();
  history_.clear();
  gated_ = 0;
  estimate_ = x0;
}

void Ekf::Predict(const RawSample& s) {
  Filter& x = now_;
  const double T = s.interval;
  const Eigen::Vector3d w = s.rate - x.b_g, f = s.value - x.b_a;
  const Eigen::Matrix3d E = ExpSo3(w * T), Eh = ExpSo3(0.5 * w * T);
  const Eigen::Matrix3d Rh = x.R * Eh;
  const Eigen::Vector3d a = Rh * f + Eigen::Vector3d(0, 0, -config_.gravity);
  x.p += x.v * T + 0.5 * a * T * T;
  x.v += a * T;
  x.R = x.R * E;
  x.rate = s.rate;

  Matrix16d F = Matrix16d::Identity();
  const Eigen::Matrix3d dadtheta = -Rh * Skew(f) * Eh.transpose();
  F.block<3, 3>(0, 3) = T * Eigen::Matrix3d::Identity();
  F.block<3, 3>(0, 6) = 0.5 * T * T * dadtheta;
  F.block<3, 3>(0, 9) = -0.5 * T * T * Rh;
  F.block<3, 3>(3, 6) = T * dadtheta;
  F.block<3, 3>(3, 9) = -T * Rh;
  F.block<3, 3>(6, 6) = E.transpose();
  F.block<3, 3>(6, 12) = -T * Eigen::Matrix3d::Identity();
  // accelerometer noise enters p and v through R_h; gyro noise theta; walks the biases
  Eigen::Matrix<double, 6, 3> G;
  G.topRows<3>() = -0.5 * T * T * Rh;
  G.bottomRows<3>() = -T * Rh;
  Matrix16d Q = Matrix16d::Zero();
  Q.block<6, 6>(0, 0) = G * config_.accel_noise.cwiseAbs2().asDiagonal() * G.transpose();
  Q.block<3, 3>(6, 6) = (T * T * config_.gyro_noise.cwiseAbs2()).asDiagonal();
  Q.block<3, 3>(9, 9) = (T * config_.accel_walk.cwiseAbs2()).asDiagonal();
  Q.block<3, 3>(12, 12) = (T * config_.gyro_walk.cwiseAbs2()).asDiagonal();
  Q(15, 15) = T * config_.baro_walk * config_.baro_walk;
  x.P = F * x.P * F.transpose() + Q;
  x.P = 0.5 * (x.P + x.P.transpose());
}

template <int M>
bool Ekf::Update(const Eigen::Matrix<double, M, 1>& r, const Eigen::Matrix<double, M, 16>& H,
                 const Eigen::Matrix<double, M, 1>& sigma) {
  Filter& x = now_;
  const Eigen::Matrix<double, M, M> Rm = sigma.cwiseAbs2().asDiagonal();
  const Eigen::Matrix<double, M, M> S = H * x.P * H.transpose() + Rm;
  const Eigen::LDLT<Eigen::Matrix<double, M, M>> ldlt(S);
  const double nis = r.dot(ldlt.solve(r));
  if (!(nis <= gate_[M])) return true;  // NaN too: never fused
  const Eigen::Matrix<double, 16, M> K = ldlt.solve(H * x.P).transpose();
  const Vector16d dx = K * r;
  const Matrix16d IKH = Matrix16d::Identity() - K * H;
  x.P = IKH * x.P * IKH.transpose() + K * Rm * K.transpose();
  x.P = 0.5 * (x.P + x.P.transpose());
  x.p += dx.segment<3>(0);
  x.v += dx.segment<3>(3);
  x.R = x.R * ExpSo3(dx.segment<3>(6));
  x.b_a += dx.segment<3>(9);
  x.b_g += dx.segment<3>(12);
  x.b_baro += dx[15];
  return false;
}

bool Ekf::Apply(const RawSample& s) {
  const Eigen::Vector3d& sig = config_.measurement_sigma[s.channel];
  switch (s.channel) {
    case kRawAccel:
      Predict(s);
      return false;
    case kRawMocapPosition:
    case kRawGnssPosition: {
      Eigen::Matrix<double, 3, 16> H = Eigen::Matrix<double, 3, 16>::Zero();
      H.block<3, 3>(0, 0).setIdentity();
      return Update<3>(s.value - now_.p, H, sig);
    }
    case kRawGnssVelocity: {
      Eigen::Matrix<double, 3, 16> H = Eigen::Matrix<double, 3, 16>::Zero();
      H.block<3, 3>(0, 3).setIdentity();
      return Update<3>(s.value - now_.v, H, sig);
    }
    case kRawMocapAttitude: {
      Eigen::Matrix<double, 3, 16> H = Eigen::Matrix<double, 3, 16>::Zero();
      H.block<3, 3>(0, 6).setIdentity();
      return Update<3>(LogSo3(now_.R.transpose() * s.attitude), H, sig);
    }
    case kRawBaro: {
      Eigen::Matrix<double, 1, 16> H = Eigen::Matrix<double, 1, 16>::Zero();
      H(0, 2) = 1;
      H(0, 15) = 1;
      return Update<1>(Eigen::Matrix<double, 1, 1>(s.value[0] - now_.p.z() - now_.b_baro), H,
                       Eigen::Matrix<double, 1, 1>(sig[0]));
    }
    case kRawMag: {
      // psi of R Exp(dtheta) to first order: dpsi = H dtheta (docs/sensors.md)
      const Eigen::Matrix3d& R = now_.R;
      const double n = R(0, 0) * R(0, 0) + R(1, 0) * R(1, 0);
      Eigen::Matrix<double, 1, 16> H = Eigen::Matrix<double, 1, 16>::Zero();
      H(0, 7) = (R(1, 0) * R(0, 2) - R(0, 0) * R(1, 2)) / n;
      H(0, 8) = (R(0, 0) * R(1, 1) - R(1, 0) * R(0, 1)) / n;
      const double r = std::remainder(s.value[0] - Heading(R), 2 * kPi);
      return Update<1>(Eigen::Matrix<double, 1, 1>(r), H, Eigen::Matrix<double, 1, 1>(sig[0]));
    }
    default:
      return false;
  }
}

void Ekf::Add(const RawSample& s) {
  // where the event belongs in validity order: after every kept event not after it
  auto pos = history_.end();
  while (pos != history_.begin() && Before(s, std::prev(pos)->sample)) --pos;
  if (pos != history_.end()) now_ = pos->before;  // rewind to the state before it
  pos = history_.insert(pos, Event{s, now_, false});
  for (auto it = pos; it != history_.end(); ++it) {
    it->before = now_;
    const bool g = Apply(it->sample);
    gated_ += static_cast<long long>(g) - static_cast<long long>(it != pos && it->gated);
    it->gated = g;
  }
  // keep the events of the last `horizon` steps (the oldest one's `before` is the checkpoint)
  const long long newest = history_.back().sample.k;
  while (history_.size() > 1 && history_.front().sample.k < newest - config_.horizon) {
    history_.pop_front();
  }
  Publish();
}

double Ekf::Nees(const State& truth) const {
  Eigen::Matrix<double, 9, 1> e;
  e.segment<3>(0) = truth.p_W - now_.p;
  e.segment<3>(3) = truth.v_W - now_.v;
  e.segment<3>(6) = LogSo3(now_.R.transpose() * RotationFromEuler(truth.euler));
  const Eigen::Matrix<double, 9, 9> p = now_.P.topLeftCorner<9, 9>();
  return e.dot(p.ldlt().solve(e));
}

void Ekf::Publish() {
  const double psi_prev = estimate_.euler.z();
  estimate_.p_W = now_.p;
  estimate_.v_W = now_.v;
  estimate_.w_B = now_.rate - now_.b_g;
  estimate_.euler = EulerFromRotation(now_.R);
  estimate_.euler.z() = psi_prev + std::remainder(estimate_.euler.z() - psi_prev, 2 * kPi);
}

}  // namespace quadsim
