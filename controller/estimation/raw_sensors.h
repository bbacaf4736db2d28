// Raw sensors (docs/sensors.md, "Raw sensors and estimators"): what a vehicle's sensors output,
// before any estimator. Each channel reuses the measured-state machinery (SensorChannel: rate,
// latency, white noise per sample, constant bias, bias random walk; controller/sensors/) and
// its seeding (two GaussianStreams per channel, so the same seed gives the same bytes in any
// run and on any thread, and one channel's settings never change another's draws).
//
// Where the accelerometer's acceleration comes from. The IMU is an integrating sensor, as real
// MEMS IMUs and PX4's EKF2 treat them (delta angles, delta velocities): sample j, taken at step
// k = j P, covers [t_{k-P}, t_k] and is computed from the TRUE states at the two instants,
//   dtheta = Log(R_{k-P}^T R_k),           w = dtheta / T              (gyroscope, T = P dt)
//   R_mid  = R_{k-P} Exp(dtheta / 2),      f_B = R_mid^T ((v_k - v_{k-P}) / T - g_W)
// with g_W = (0, 0, -g). The velocity difference is the plant integrator's own mean
// acceleration over the interval (for RK4 exactly the stage-weighted mean sum_s b_s a_s of the
// stage accelerations, the weights the engine's logs use), so no plant needs to expose its
// derivative and both plants give it the same way; a sample is causal (it needs nothing after
// t_k). At rest and level f_B = (0, 0, +g) exactly; in free fall 0.
#ifndef QUADSIM_CONTROLLER_ESTIMATION_RAW_SENSORS_H_
#define QUADSIM_CONTROLLER_ESTIMATION_RAW_SENSORS_H_

#include <array>
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include "controller/sensors/gaussian.h"
#include "controller/sensors/sensors.h"
#include "controller/vehicle/state.h"

namespace quadsim {

// Units: accel m/s^2 (specific force, body frame), gyro rad/s (body frame), mocap_position and
// gnss_position m (world), mocap_attitude rad (a body-frame error rotation, as the attitude
// channel of controller/sensors/), gnss_velocity m/s (world), baro m (altitude, the first
// component of noise, bias and random_walk; the others unused), mag rad (heading psi, likewise
// the first component).
enum RawChannelId {
  kRawAccel = 0,
  kRawGyro,
  kRawMocapPosition,
  kRawMocapAttitude,
  kRawGnssPosition,
  kRawGnssVelocity,
  kRawBaro,
  kRawMag,
};
constexpr int kNumRawChannels = 8;
// "accel", "gyro", "mocap_position", "mocap_attitude", "gnss_position", "gnss_velocity",
// "baro", "mag".
const char* RawChannelName(int channel);

struct RawChannel {
  bool enabled = false;
  SensorChannel sensor;  // rate, latency, noise, bias, random_walk (controller/sensors/)
  // 1 sigma of the bias a unit may have at power-on, per axis (the datasheet's offset): the
  // estimators' prior for it. The bias the simulated unit has is sensor.bias.
  Eigen::Vector3d bias_sigma = Eigen::Vector3d::Zero();
};

struct RawSensorConfig {
  std::array<RawChannel, kNumRawChannels> channel;
  // Accelerometer errors beyond bias and noise: scale-factor error per axis (fraction, 0 = none)
  // and axis misalignment as a small rotation of the sensing axes (rad):
  //   f_meas = diag(1 + scale) Exp(misalignment)^T f_B + b + n.
  Eigen::Vector3d accel_scale = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_misalignment = Eigen::Vector3d::Zero();
  double gravity = 9.81;        // m/s^2
  unsigned long long seed = 1;  // every draw follows it
};

// The shipped rigs (docs/sensors.md gives the sources): "pose_imu" (IMU + motion-capture pose)
// and "gnss_imu" (IMU + GNSS + barometer + magnetometer). Not the measured-state presets of
// controller/sensors/ ("perfect", "mocap_imu"), which keep their meaning.
const std::vector<std::string>& RawRigNames();
// Sets *out (its seed unchanged) to the rig `name`; false for an unknown name.
bool RawRig(const std::string& name, RawSensorConfig* out);

// "" or "<channel>.<field>: what is wrong" against the plant step dt [s]: each enabled
// channel as ValidateSensorChannel; accel and gyro enabled, at one rate and without latency
// (the IMU drives the estimators' prediction); every other enabled channel's period and
// latency whole multiples of the IMU period; at least one position source (mocap_position,
// gnss_position); scale and misalignment finite, gravity > 0.
std::string ValidateRawSensorConfig(const RawSensorConfig& config, double dt);

// One raw sample, as an estimator receives it.
struct RawSample {
  int channel = kRawAccel;  // kRawAccel: one IMU sample (accel in value, gyro in rate)
  long long k = 0;          // step of validity (the sample describes the vehicle at t = k dt)
  double t = 0;             // s, time of validity
  double interval = 0;      // s, IMU only: the sample covers [t - interval, t]
  Eigen::Vector3d value = Eigen::Vector3d::Zero();  // see RawChannelId for the units
  Eigen::Vector3d rate = Eigen::Vector3d::Zero();   // IMU only: gyro, rad/s
  Eigen::Matrix3d attitude = Eigen::Matrix3d::Identity();  // mocap_attitude: R_WB measured
};

class RawSensors {
 public:
  // Null (and *error) when ValidateRawSensorConfig refuses it.
  static std::unique_ptr<RawSensors> Create(const RawSensorConfig& config, double dt,
                                            std::string* error);

  const RawSensorConfig& config() const { return config_; }
  // Steps of one IMU period.
  long long imu_period() const { return channel_[kRawAccel].period; }
  // The plant step [s] the sensors sample on.
  double dt() const { return dt_; }
  // The largest latency of an enabled channel, in steps (how far back an estimator replays).
  long long max_latency() const;

  // The bias channel c's next sample will carry (its random walk so far), in its unit.
  const Eigen::Vector3d& bias(int c) const { return channel_[c].bias; }

  // Back to the start of a flight (the same draws again).
  void Reset();
  // Once per step k = 0, 1, 2, ... in order, with the true state at t = k dt. Appends to *out
  // the samples that ARRIVE at step k (validity k - latency), the IMU first, then the others
  // in channel order. The first IMU sample is at k = P (it needs the interval [0, P dt]).
  // Throws std::logic_error for a step out of order.
  void Sample(long long k, const State& x_true, std::vector<RawSample>* out);

 private:
  struct Channel {
    long long period = 1;   // steps
    long long latency = 0;  // steps
    double walk_step = 0;   // sqrt(period dt), s^0.5
    GaussianStream noise_draws, walk_draws;
    Eigen::Vector3d bias = Eigen::Vector3d::Zero();
  };
  RawSensors(const RawSensorConfig& config, double dt);
  // b_j + n_j of the channel's next sample; then b_{j+1}.
  Eigen::Vector3d Error(int c);

  RawSensorConfig config_;
  double dt_;
  std::array<Channel, kNumRawChannels> channel_;
  std::deque<std::pair<long long, RawSample>> pending_;  // (arrival step, sample)
  State imu_last_;  // the true state at the last IMU instant
  long long last_k_ = -1;
};

// [v]x, the cross-product matrix: Skew(a) b = a x b.
inline Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}
// Rotation-vector maps (rad) and the heading of R_WB (psi = atan2(R10, R00)).
Eigen::Matrix3d ExpSo3(const Eigen::Vector3d& v);
Eigen::Vector3d LogSo3(const Eigen::Matrix3d& r);
double Heading(const Eigen::Matrix3d& r);

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_ESTIMATION_RAW_SENSORS_H_
