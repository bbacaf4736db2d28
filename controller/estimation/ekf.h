// The error-state extended Kalman filter (docs/sensors.md, "ekf"; Sola, "Quaternion kinematics
// for the error-state Kalman filter", 2017, sections 5 and 7, with the body-frame ("local")
// attitude error).
//
// Nominal state: p_W, v_W, R_WB, accelerometer bias b_a, gyroscope bias b_g (body frame) and a
// barometer offset b_baro (m; its covariance stays 0 without a barometer). Error state, 16:
//   dx = [dp (0..2), dv (3..5), dtheta (6..8, R = R_hat Exp(dtheta)), db_a (9..11),
//         db_g (12..14), db_baro (15)].
// Prediction, per IMU sample (f_m, w_m over the interval T ending at its time, raw_sensors.h):
//   w = w_m - b_g, f = f_m - b_a, E = Exp(w T), E_h = Exp(w T / 2), R_h = R E_h,
//   a = R_h f + g_W, p += v T + a T^2 / 2, v += a T, R = R E;
//   F = I + [dp/dv = T I, dp/dtheta = -T^2/2 R_h [f]x E_h^T, dp/db_a = -T^2/2 R_h,
//            dv/dtheta = -T R_h [f]x E_h^T, dv/db_a = -T R_h, dtheta/dtheta = E^T - I,
//            dtheta/db_g = -T I],
//   P = F P F^T + G diag(s_a^2) G^T + T^2 diag(s_g^2) + T diag(walks^2)   (G: dp -T^2/2 R_h,
//       dv -T R_h), with s_a, s_g the per-sample noise of the accelerometer and gyroscope
//       (the sensors' own `noise`) and the walks their `random_walk` densities.
// Updates, each at its time of validity (below): innovation r, Jacobian H, noise Rm = the
// sensor's per-sample variance; S = H P H^T + Rm; gated when r^T S^-1 r exceeds the chi-square
// quantile of probability `gate_probability` for dim(r); else K = P H^T S^-1, dx = K r,
// P = (I - K H) P (I - K H)^T + K Rm K^T (Joseph form), injected into the nominal state
// (R = R Exp(dtheta)) and reset to 0 (the reset Jacobian taken as I, Sola 7.3's first order).
//   mocap/gnss position: r = z - p, H = [I 0 ...]; gnss velocity: r = z - v;
//   mocap attitude: r = Log(R^T R_m), H = I on dtheta; baro: r = z - (p_z + b_baro);
//   mag heading: r = wrap(z - psi(R)), H = dpsi/dtheta.
// Time of validity (a delayed-state buffer, as PX4's EKF2 fuses on a delayed horizon): the
// filter keeps every event (IMU sample or measurement) of the last max-latency steps with the
// state and covariance before it. A measurement that arrives late is inserted at its validity
// (after the IMU sample ending there and the measurements of that instant in channel order), the
// filter rewinds to the state before it, fuses it, and replays the later events. The estimate
// is then exactly the one a latency-free sensor would have produced once the same samples have
// arrived (tests/controller/test_estimation.cc, replay to 1e-12).
// Initial covariance and process noise come from the sensors (EkfConfigFor, documented).
#ifndef QUADSIM_CONTROLLER_ESTIMATION_EKF_H_
#define QUADSIM_CONTROLLER_ESTIMATION_EKF_H_

#include <array>
#include <deque>

#include <Eigen/Dense>

#include "controller/estimation/estimator.h"

namespace quadsim {

using Matrix16d = Eigen::Matrix<double, 16, 16>;
using Vector16d = Eigen::Matrix<double, 16, 1>;

struct EkfConfig {
  double gravity = 9.81;  // m/s^2
  // per-sample white noise of the IMU (1 sigma per axis) and the bias random-walk densities
  Eigen::Vector3d accel_noise = Eigen::Vector3d::Zero();  // m/s^2
  Eigen::Vector3d gyro_noise = Eigen::Vector3d::Zero();   // rad/s
  Eigen::Vector3d accel_walk = Eigen::Vector3d::Zero();   // m/s^2/sqrt(s)
  Eigen::Vector3d gyro_walk = Eigen::Vector3d::Zero();    // rad/s/sqrt(s)
  double baro_walk = 0;                                   // m/sqrt(s)
  // the initial error state's 1 sigma, in the order of the error state
  Vector16d initial_sigma = Vector16d::Zero();
  // per channel (RawChannelId), the measurement's 1 sigma per axis (baro, mag: [0])
  std::array<Eigen::Vector3d, kNumRawChannels> measurement_sigma;
  double gate_probability = 0.9999;  // chi-square gate of the normalised innovation
  long long horizon = 0;  // steps of events kept for replay (>= the largest latency)
};

// The configuration for these sensors: the IMU's noise and walks as above; measurement sigma =
// each channel's `noise`; initial sigma: position, velocity and attitude kEkfMinSigma (the
// alignment is exact: Estimator::Reset starts the filter at the true initial state, so their
// initial error is 0, and a larger prior would only let the first measurements' noise in),
// biases the channels' bias_sigma (accel, gyro, baro[0]: the estimate starts at 0, the unit's
// power-on bias is unknown); horizon the largest latency plus one IMU period. Every sigma of a
// channel that is enabled but exact (0) is floored at kEkfMinSigma in its unit, so the filter
// keeps listening to an exact sensor without a singular innovation.
EkfConfig EkfConfigFor(const RawSensors& sensors);
constexpr double kEkfMinSigma = 1e-6;

// The chi-square quantile of probability p for 1, 2 or 3 degrees of freedom (closed-form CDF,
// bisection to 1e-12 relative); +infinity for p >= 1 (gate_probability 1: no gate).
double ChiSquareQuantile(int dof, double p);

class Ekf : public Estimator {
 public:
  explicit Ekf(const EkfConfig& config);
  std::string Name() const override { return "ekf"; }
  void Reset(const State& x0, long long k0) override;
  void Add(const RawSample& sample) override;
  State Estimate() const override { return estimate_; }
  Eigen::Matrix<double, 16, 1> Sigma() const override;
  long long gated() const override { return gated_; }
  double Nees(const State& truth) const override;

  const Matrix16d& covariance() const { return now_.P; }
  // The nominal biases.
  Eigen::Vector3d accel_bias() const { return now_.b_a; }
  Eigen::Vector3d gyro_bias() const { return now_.b_g; }
  Eigen::Matrix3d attitude() const { return now_.R; }

 private:
  struct Filter {
    Eigen::Vector3d p = Eigen::Vector3d::Zero(), v = Eigen::Vector3d::Zero();
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    Eigen::Vector3d b_a = Eigen::Vector3d::Zero(), b_g = Eigen::Vector3d::Zero();
    double b_baro = 0;
    Matrix16d P = Matrix16d::Zero();
    Eigen::Vector3d rate = Eigen::Vector3d::Zero();  // latest gyro sample
  };
  struct Event {
    RawSample sample;
    Filter before;
    bool gated = false;
  };
  // Applies one event to now_ (returns whether a measurement was gated).
  bool Apply(const RawSample& s);
  void Predict(const RawSample& s);
  template <int M>
  bool Update(const Eigen::Matrix<double, M, 1>& r, const Eigen::Matrix<double, M, 16>& H,
              const Eigen::Matrix<double, M, 1>& sigma);
  void Publish();

  EkfConfig config_;
  std::array<double, 4> gate_{};  // by dimension 1..3
  Filter now_;
  std::deque<Event> history_;
  long long gated_ = 0;
  State estimate_;
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_ESTIMATION_EKF_H_
