#include "controller/sensors/sensors.h"

#include <cmath>
#include <sstream>

namespace quadsim {
namespace {

constexpr double kPi = 3.14159265358979323846;

// x within 1e-9 (relative) of a whole number.
bool Whole(double x) { return std::abs(x - std::round(x)) <= 1e-9 * std::max(1.0, x); }

}  // namespace

std::string ValidateSensorChannel(const SensorChannel& c, double dt) {
  std::ostringstream os;
  if (!std::isfinite(c.rate) || c.rate < 0) {
    os << "rate: must be >= 0 Hz (0: every step), got " << c.rate;
  } else if (c.rate > 0 && c.rate * dt > 1.0 + 1e-9) {
    os << "rate: " << c.rate << " Hz is faster than the plant step (1/dt = " << 1.0 / dt
       << " Hz)";
  } else if (c.rate > 0 && !Whole(1.0 / (c.rate * dt))) {
    os << "rate: the period 1/" << c.rate << " Hz is " << 1.0 / (c.rate * dt)
       << " plant steps of " << dt << " s, not a whole number";
  } else if (!std::isfinite(c.latency) || c.latency < 0 || c.latency > kMaxSensorLatency) {
    os << "latency: must be in [0, " << kMaxSensorLatency << "] s, got " << c.latency;
  } else if (!Whole(c.latency / dt)) {
    os << "latency: " << c.latency << " s is " << c.latency / dt << " plant steps of " << dt
       << " s, not a whole number";
  } else if (!c.noise.allFinite() || (c.noise.array() < 0).any()) {
    os << "noise: must be finite and >= 0 (a standard deviation per sample)";
  } else if (!c.bias.allFinite()) {
    os << "bias: must be finite";
  } else if (!c.random_walk.allFinite() || (c.random_walk.array() < 0).any()) {
    os << "random_walk: must be finite and >= 0 (a density per sqrt(s))";
  } else {
    const double period = c.rate > 0 ? std::round(1.0 / (c.rate * dt)) : 1.0;
    const double in_flight = std::round(c.latency / dt) / period + 1.0;
    if (in_flight > static_cast<double>(kMaxSamplesInFlight)) {
      os << "latency: " << c.latency << " s holds " << in_flight
         << " samples in flight at this rate and step, more than the limit "
         << kMaxSamplesInFlight << "; lower the latency or the rate";
    }
  }
  return os.str();
}

bool SensorChannel::Exact() const {
  return (noise.array() == 0).all() && (bias.array() == 0).all() &&
         (random_walk.array() == 0).all();
}

bool SensorChannel::Perfect() const { return Exact() && rate == 0 && latency == 0; }

const char* SensorChannelName(int channel) {
  static const char* const kNames[kNumSensorChannels] = {"position", "velocity", "attitude",
                                                         "rates"};
  return kNames[channel];
}

bool SensorConfig::Perfect() const {
  for (const SensorChannel& c : channel) {
    if (!c.Perfect()) return false;
  }
  return true;
}

const std::vector<std::string>& SensorPresetNames() {
  static const std::vector<std::string> kNames = {"perfect", "mocap_imu"};
  return kNames;
}

bool SensorPreset(const std::string& name, SensorConfig* out) {
  const unsigned long long seed = out->seed;
  if (name == "perfect") {
    *out = SensorConfig{};
  } else if (name == "mocap_imu") {
    // Motion capture for position, velocity and attitude, an IMU gyro for the body rates
    // (docs/sensors.md has the sources and the reasoning):
    // - motion capture at 100 Hz with RotorPy's MotionCapture default noise densities
    //   (rotorpy/sensors/external_mocap.py: position 0.0005 m/sqrt(Hz), velocity 0.005
    //   m/s/sqrt(Hz), attitude 0.0005 rad/sqrt(Hz)), turned into a per-sample standard
    //   deviation the way RotorPy does, sigma = density * sqrt(rate / 2): 3.5 mm, 35 mm/s,
    //   3.5 mrad (0.2 deg). The velocity is the motion-capture system's own (RotorPy's twist
    //   output, from differentiated poses). Latency 5 ms: an assumed processing and link delay
    //   (no datasheet value), the same for the three.
    // - gyro: Bosch BMI088 datasheet (BST-BMI088-DS001, table 2), rate noise density
    //   0.014 deg/s/sqrt(Hz), sampled at 1 kHz (ODR up to 2 kHz): sigma = density *
    //   sqrt(1000 / 2) = 5.5 mrad/s. The datasheet gives a bias stability (2 deg/h) but no
    //   random-walk density; the walk is the PX4 SITL Gazebo IMU plugin's default gyroscope
    //   random walk, 2 * 4 / 3600 deg/s/sqrt(s) = 3.88e-5 rad/s/sqrt(s). No constant bias (a
    //   flight controller calibrates it at boot), no latency.
    SensorConfig c;
    const double mocap_rate = 100.0, gyro_rate = 1000.0;
    for (int ch : {kSensorPosition, kSensorVelocity, kSensorAttitude}) {
      c.channel[ch].rate = mocap_rate;
      c.channel[ch].latency = 0.005;
    }
    c.channel[kSensorPosition].noise.setConstant(0.0005 * std::sqrt(mocap_rate / 2));
    c.channel[kSensorVelocity].noise.setConstant(0.005 * std::sqrt(mocap_rate / 2));
    c.channel[kSensorAttitude].noise.setConstant(0.0005 * std::sqrt(mocap_rate / 2));
    SensorChannel& gyro = c.channel[kSensorRates];
    gyro.rate = gyro_rate;
    gyro.noise.setConstant(0.014 * kPi / 180 * std::sqrt(gyro_rate / 2));
    gyro.random_walk.setConstant(2.0 * 4.0 / 3600.0 * kPi / 180);
    *out = c;
  } else {
    return false;
  }
  out->seed = seed;
  return true;
}

std::string ValidateSensorConfig(const SensorConfig& config, double dt) {
  for (int ch = 0; ch < kNumSensorChannels; ++ch) {
    const std::string e = ValidateSensorChannel(config.channel[ch], dt);
    if (!e.empty()) return std::string(SensorChannelName(ch)) + "." + e;
  }
  return "";
}

}  // namespace quadsim
