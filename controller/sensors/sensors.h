// What the controller measures of the true state (docs/sensors.md): four channels, position,
// velocity, attitude and body rates, each with its own rate (sample and hold), latency, white
// noise, constant bias and bias random walk, in SI units. The default is the perfect sensor
// (every channel the true value at every step), which the thesis scenarios fly.
#ifndef QUADSIM_CONTROLLER_SENSORS_SENSORS_H_
#define QUADSIM_CONTROLLER_SENSORS_SENSORS_H_

#include <array>
#include <string>
#include <vector>

#include <Eigen/Dense>

namespace quadsim {

// Channel units: position m (world frame), velocity m/s (world frame), attitude rad (a rotation
// vector in the body frame, see docs/sensors.md), rates rad/s (body frame).
struct SensorChannel {
  double rate = 0.0;     // Hz; 0 = every plant step. Its period must be a whole number of steps.
  double latency = 0.0;  // s; what is read at t was sampled at t - latency (whole steps)
  Eigen::Vector3d noise = Eigen::Vector3d::Zero();        // per-sample standard deviation
  Eigen::Vector3d bias = Eigen::Vector3d::Zero();         // constant bias (the walk's start)
  Eigen::Vector3d random_walk = Eigen::Vector3d::Zero();  // bias random-walk density, unit/sqrt(s)

  // No noise, no bias, no walk: every sample is the true value exactly.
  bool Exact() const;
  // Exact, at every step and without latency: the true value at every step.
  bool Perfect() const;
};

enum SensorChannelId { kSensorPosition = 0, kSensorVelocity, kSensorAttitude, kSensorRates };
constexpr int kNumSensorChannels = 4;
// "position", "velocity", "attitude", "rates" (the scenario keys).
const char* SensorChannelName(int channel);

struct SensorConfig {
  std::array<SensorChannel, kNumSensorChannels> channel;
  unsigned long long seed = 1;  // every draw of the sensor (white noise and walk) follows it

  bool Perfect() const;
};

// The shipped presets: "perfect" and "mocap_imu" (docs/sensors.md gives the sources).
const std::vector<std::string>& SensorPresetNames();
// Sets *out (its seed unchanged) to the preset `name`; false for an unknown name.
bool SensorPreset(const std::string& name, SensorConfig* out);

// Checks one channel against the plant step dt [s]: "" or "<field>: what is wrong" (rate,
// latency, noise, bias, random_walk; the raw sensors of controller/estimation/ reuse it).
std::string ValidateSensorChannel(const SensorChannel& channel, double dt);

// Checks `config` against the plant step dt [s]. Returns "" or a message naming the channel and
// field ("position.rate: ...", "rates.latency: ...") and what is wrong.
std::string ValidateSensorConfig(const SensorConfig& config, double dt);

// Limits (apps/scenarios/README.md): rates up to 1/dt, latency up to 1 s and at most this many
// samples of a channel in flight at once (the memory a latency takes).
constexpr double kMaxSensorLatency = 1.0;        // s
constexpr long long kMaxSamplesInFlight = 100000;

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_SENSORS_SENSORS_H_
