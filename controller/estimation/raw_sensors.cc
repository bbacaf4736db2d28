#include "controller/estimation/raw_sensors.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadsim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kTwoPi = 2 * kPi;
// The raw channels' draws use streams 64 + 2c (white noise) and 65 + 2c (walk) of the seed:
// disjoint from the measured-state channels' 0 .. 7.
constexpr std::uint64_t kStreamBase = 64;

bool Multiple(long long steps, long long period) { return steps % period == 0; }

}  // namespace

Eigen::Matrix3d ExpSo3(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  if (angle < 1e-8) return Eigen::Matrix3d::Identity() + Skew(v) + 0.5 * Skew(v) * Skew(v);
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

Eigen::Vector3d LogSo3(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  Eigen::Vector3d v = aa.angle() * aa.axis();
  if (aa.angle() < 1e-8) {
    // near the identity AngleAxis loses the axis' precision: the skew part is the answer
    v = 0.5 * Eigen::Vector3d(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  }
  return v;
}

double Heading(const Eigen::Matrix3d& r) { return std::atan2(r(1, 0), r(0, 0)); }

const char* RawChannelName(int channel) {
  static const char* const kNames[kNumRawChannels] = {
      "accel", "gyro", "mocap_position", "mocap_attitude", "gnss_position", "gnss_velocity",
      "baro", "mag"};
  return kNames[channel];
}

const std::vector<std::string>& RawRigNames() {
  static const std::vector<std::string> kNames = {"pose_imu", "gnss_imu"};
  return kNames;
}

bool RawRig(const std::string& name, RawSensorConfig* out) {
  const unsigned long long seed = out->seed;
  RawSensorConfig c;
  // The IMU of both rigs (docs/sensors.md, "Rigs"): a BMI088-class unit at 1 kHz.
  // - accelerometer: noise density 175 ug/sqrt(Hz) (BMI088 datasheet BST-BMI088-DS001),
  //   sigma = density * sqrt(rate / 2) = 38.4 mm/s^2 per sample; bias random walk and power-on
  //   bias sigma the PX4 SITL / RotorS Gazebo IMU plugin's defaults (0.006 m/s^2/sqrt(s),
  //   20 mg); the simulated unit is calibrated (bias 0).
  // - gyroscope: the mocap_imu preset's rates channel, read from it (0.014 deg/s/sqrt(Hz):
  //   5.46 mrad/s per sample at 1 kHz; walk 3.88e-5 rad/s/sqrt(s)); power-on bias sigma
  //   0.5 deg/s (the Gazebo plugin's).
  SensorConfig mocap_imu;
  SensorPreset("mocap_imu", &mocap_imu);
  const double imu_rate = 1000.0, g0 = 9.81;
  RawChannel& accel = c.channel[kRawAccel];
  accel.enabled = true;
  accel.sensor.rate = imu_rate;
  accel.sensor.noise.setConstant(175e-6 * g0 * std::sqrt(imu_rate / 2));
  accel.sensor.random_walk.setConstant(0.006);
  accel.bias_sigma.setConstant(20e-3 * 9.8);
  RawChannel& gyro = c.channel[kRawGyro];
  gyro.enabled = true;
  gyro.sensor = mocap_imu.channel[kSensorRates];
  gyro.bias_sigma.setConstant(0.5 * kPi / 180);
  if (name == "pose_imu") {
    // Motion-capture pose: the mocap_imu preset's position and attitude channels, read from it
    // (100 Hz, 5 ms, RotorPy's MotionCapture densities: 3.54 mm and 3.54 mrad per sample), no
    // velocity output.
    c.channel[kRawMocapPosition].enabled = true;
    c.channel[kRawMocapPosition].sensor = mocap_imu.channel[kSensorPosition];
    c.channel[kRawMocapAttitude].enabled = true;
    c.channel[kRawMocapAttitude].sensor = mocap_imu.channel[kSensorAttitude];
  } else if (name == "gnss_imu") {
    // GNSS (u-blox M8/M9 class) at 10 Hz with 100 ms latency: white noise per sample 0.5 m
    // horizontal (PX4 EKF2_GPS_P_NOISE's default), 1.0 m vertical (assumed twice), velocity
    // 0.05 m/s (the M8 datasheet's velocity accuracy).
    for (int ch : {kRawGnssPosition, kRawGnssVelocity}) {
      c.channel[ch].enabled = true;
      c.channel[ch].sensor.rate = 10.0;
      c.channel[ch].sensor.latency = 0.1;
    }
    c.channel[kRawGnssPosition].sensor.noise << 0.5, 0.5, 1.0;
    c.channel[kRawGnssVelocity].sensor.noise.setConstant(0.05);
    // Barometer (MS5611 class) at 50 Hz: 0.1 m per sample (0.012 mbar RMS at OSR 4096), a slow
    // drift 0.01 m/sqrt(s) (assumed), power-on offset sigma 0.5 m (assumed).
    RawChannel& baro = c.channel[kRawBaro];
    baro.enabled = true;
    baro.sensor.rate = 50.0;
    baro.sensor.noise[0] = 0.1;
    baro.sensor.random_walk[0] = 0.01;
    baro.bias_sigma[0] = 0.5;
    // Magnetometer heading at 50 Hz: 1 deg per sample (assumed, a calibrated compass).
    RawChannel& mag = c.channel[kRawMag];
    mag.enabled = true;
    mag.sensor.rate = 50.0;
    mag.sensor.noise[0] = kPi / 180;
  } else {
    return false;
  }
  *out = c;
  out->seed = seed;
  return true;
}

std::string ValidateRawSensorConfig(const RawSensorConfig& config, double dt) {
  if (!(config.gravity > 0) || !std::isfinite(config.gravity)) return "gravity: must be > 0";
  if (!config.accel_scale.allFinite() || (config.accel_scale.array() <= -1).any()) {
    return "accel.scale: must be finite and > -1";
  }
  if (!config.accel_misalignment.allFinite() || config.accel_misalignment.norm() > 0.5) {
    return "accel.misalignment: must be finite and a small rotation (|m| <= 0.5 rad)";
  }
  for (int c = 0; c < kNumRawChannels; ++c) {
    const RawChannel& ch = config.channel[c];
    if (!ch.enabled) continue;
    std::string e = ValidateSensorChannel(ch.sensor, dt);
    if (e.empty() && (!ch.bias_sigma.allFinite() || (ch.bias_sigma.array() < 0).any())) {
      e = "bias_sigma: must be finite and >= 0";
    }
    if (!e.empty()) return std::string(RawChannelName(c)) + "." + e;
  }
  const RawChannel& accel = config.channel[kRawAccel];
  const RawChannel& gyro = config.channel[kRawGyro];
  if (!accel.enabled || !gyro.enabled) return "accel: an IMU (accel and gyro) is required";
  if (accel.sensor.rate != gyro.sensor.rate) {
    return "gyro.rate: must equal accel.rate (one IMU)";
  }
  for (int c : {kRawAccel, kRawGyro}) {
    if (config.channel[c].sensor.latency != 0) {
      return std::string(RawChannelName(c)) + ".latency: the IMU has none here (it drives the "
             "estimators' prediction)";
    }
  }
  const long long imu = accel.sensor.rate > 0 ? std::llround(1.0 / (accel.sensor.rate * dt)) : 1;
  for (int c = kRawMocapPosition; c < kNumRawChannels; ++c) {
    const RawChannel& ch = config.channel[c];
    if (!ch.enabled) continue;
    const long long p = ch.sensor.rate > 0 ? std::llround(1.0 / (ch.sensor.rate * dt)) : 1;
    const long long l = std::llround(ch.sensor.latency / dt);
    if (!Multiple(p, imu)) {
      return std::string(RawChannelName(c)) + ".rate: its period must be a whole number of IMU "
             "periods";
    }
    if (!Multiple(l, imu)) {
      return std::string(RawChannelName(c)) + ".latency: must be a whole number of IMU periods";
    }
  }
  if (!config.channel[kRawMocapPosition].enabled && !config.channel[kRawGnssPosition].enabled) {
    return "mocap_position: a position source (mocap_position or gnss_position) is required";
  }
  return "";
}

std::unique_ptr<RawSensors> RawSensors::Create(const RawSensorConfig& config, double dt,
                                               std::string* error) {
  const std::string e = ValidateRawSensorConfig(config, dt);
  if (!e.empty()) {
    if (error != nullptr) *error = e;
    return nullptr;
  }
  return std::unique_ptr<RawSensors>(new RawSensors(config, dt));
}

RawSensors::RawSensors(const RawSensorConfig& config, double dt) : config_(config), dt_(dt) {
  for (int c = 0; c < kNumRawChannels; ++c) {
    Channel& ch = channel_[c];
    const SensorChannel& s = config.channel[c].sensor;
    ch.period = s.rate > 0 ? std::llround(1.0 / (s.rate * dt)) : 1;
    ch.latency = std::llround(s.latency / dt);
    ch.walk_step = std::sqrt(static_cast<double>(ch.period) * dt);
    ch.noise_draws = GaussianStream(config.seed, kStreamBase + 2 * c);
    ch.walk_draws = GaussianStream(config.seed, kStreamBase + 2 * c + 1);
  }
  Reset();
}

long long RawSensors::max_latency() const {
  long long m = 0;
  for (int c = 0; c < kNumRawChannels; ++c) {
    if (config_.channel[c].enabled) m = std::max(m, channel_[c].latency);
  }
  return m;
}

void RawSensors::Reset() {
  for (int c = 0; c < kNumRawChannels; ++c) {
    channel_[c].noise_draws.Reset();
    channel_[c].walk_draws.Reset();
    channel_[c].bias = config_.channel[c].sensor.bias;
  }
  pending_.clear();
  last_k_ = -1;
}

Eigen::Vector3d RawSensors::Error(int c) {
  Channel& ch = channel_[c];
  const SensorChannel& s = config_.channel[c].sensor;
  Eigen::Vector3d e = ch.bias;
  for (int i = 0; i < 3; ++i) e[i] += s.noise[i] * ch.noise_draws.Next();
  for (int i = 0; i < 3; ++i) ch.bias[i] += s.random_walk[i] * ch.walk_step * ch.walk_draws.Next();
  return e;
}

void RawSensors::Sample(long long k, const State& x, std::vector<RawSample>* out) {
  if (k != last_k_ + 1) {
    throw std::logic_error("RawSensors::Sample: step " + std::to_string(k) + " after step " +
                           std::to_string(last_k_) + " (steps must come in order from 0)");
  }
  last_k_ = k;
  const double t = static_cast<double>(k) * dt_;
  const Eigen::Matrix3d r_wb = RotationFromEuler(x.euler);
  // the IMU: the interval [t - T, t] ending now (none at k = 0)
  const long long p_imu = channel_[kRawAccel].period;
  if (k % p_imu == 0) {
    if (k > 0) {
      const double interval = static_cast<double>(p_imu) * dt_;
      const Eigen::Matrix3d r0 = RotationFromEuler(imu_last_.euler);
      const Eigen::Vector3d dtheta = LogSo3(r0.transpose() * r_wb);
      const Eigen::Matrix3d r_mid = r0 * ExpSo3(0.5 * dtheta);
      const Eigen::Vector3d a_w = (x.v_W - imu_last_.v_W) / interval;
      const Eigen::Vector3d f_b =
          r_mid.transpose() * (a_w + Eigen::Vector3d(0, 0, config_.gravity));
      RawSample s;
      s.channel = kRawAccel;
      s.k = k;
      s.t = t;
      s.interval = interval;
      s.value = (Eigen::Vector3d::Ones() + config_.accel_scale).asDiagonal() *
                    (ExpSo3(config_.accel_misalignment).transpose() * f_b) +
                Error(kRawAccel);
      s.rate = dtheta / interval + Error(kRawGyro);
      out->push_back(s);
    }
    imu_last_ = x;
  }
  // the other channels, taken now, delivered after their latency
  for (int c = kRawMocapPosition; c < kNumRawChannels; ++c) {
    if (!config_.channel[c].enabled || k % channel_[c].period != 0) continue;
    RawSample s;
    s.channel = c;
    s.k = k;
    s.t = t;
    const Eigen::Vector3d e = Error(c);
    switch (c) {
      case kRawMocapPosition:
      case kRawGnssPosition:
        s.value = x.p_W + e;
        break;
      case kRawGnssVelocity:
        s.value = x.v_W + e;
        break;
      case kRawMocapAttitude:
        s.attitude = r_wb * ExpSo3(e);
        s.value = LogSo3(s.attitude);
        break;
      case kRawBaro:
        s.value[0] = x.p_W.z() + e[0];
        break;
      case kRawMag:
        s.value[0] = std::remainder(Heading(r_wb) + e[0], kTwoPi);
        break;
    }
    pending_.emplace_back(k + channel_[c].latency, s);
  }
  // deliver in (arrival, validity, channel) order: pending_ is in validity order per channel;
  // pick every arrived sample, ordered
  std::vector<RawSample> arrived;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->first <= k) {
      arrived.push_back(it->second);
      it = pending_.erase(it);
    } else {
      ++it;
    }
  }
  std::stable_sort(arrived.begin(), arrived.end(), [](const RawSample& a, const RawSample& b) {
    return a.k != b.k ? a.k < b.k : a.channel < b.channel;
  });
  out->insert(out->end(), arrived.begin(), arrived.end());
}

}  // namespace quadsim
