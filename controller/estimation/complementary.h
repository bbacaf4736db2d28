// The complementary estimator (docs/sensors.md, "complementary"): a Mahony-style attitude filter
// (Mahony, Hamel & Pflimlin, IEEE TAC 2008: the gyro integrated on SO(3) and pulled towards a
// measured attitude, with an integral term estimating the gyro bias) and a fixed-gain
// second-order position/velocity observer driven by the accelerometer.
//
// Per IMU sample (f_m, w_m over T): w = w_m - b_g, R_h = R Exp(w T / 2), R = R Exp(w T),
//   a = R_h f_m + g_W, p += v T + a T^2 / 2, v += a T.
// Per attitude measurement (period T_m), e = Log(R(t_v)^T R_m) (body frame, against the
//   estimate at the sample's time of validity t_v, kept for the largest latency):
//   R = R Exp(k_P T_m e), b_g -= k_I T_m e. Without a mocap attitude the tilt is pulled
//   towards the accelerometer's gravity direction (e = f_m/|f_m| x (R^T e_z), the classic
//   Mahony term: right in hover, biased in accelerated flight, where a quadrotor's
//   accelerometer measures its thrust direction) and the heading towards the magnetometer
//   (e_psi = wrap(psi_m - psi(R(t_v))), R = Rz(k_P T_m e_psi) R).
// Per position measurement: r = p_m - p(t_v); p += 2 zeta w_n T_m r, v += w_n^2 T_m r (the
//   continuous observer's gains L1 = 2 zeta w_n, L2 = w_n^2 applied over the sample period);
//   GNSS velocity: v += (1 - exp(-T_m / tau_v)) (v_m - v(t_v)); baro: p_z likewise with
//   w_n (no offset estimate).
#ifndef QUADSIM_CONTROLLER_ESTIMATION_COMPLEMENTARY_H_
#define QUADSIM_CONTROLLER_ESTIMATION_COMPLEMENTARY_H_

#include <array>
#include <deque>

#include <Eigen/Dense>

#include "controller/estimation/estimator.h"

namespace quadsim {

struct ComplementaryConfig {
  double gravity = 9.81;         // m/s^2
  double attitude_kp = 2.0;      // 1/s, attitude correction (k_P)
  double gyro_bias_ki = 1.0;     // 1/s^2, bias integral (k_I): with k_P, a critically damped
                                 // second-order loop of 1 rad/s
  double position_wn = 3.0;      // rad/s, position/velocity observer bandwidth (w_n)
  double position_zeta = 1.0;    // its damping
  double velocity_tau = 0.5;     // s, GNSS velocity correction time constant
  long long horizon = 0;         // steps of past estimates kept (>= the largest latency)
  std::array<double, kNumRawChannels> period{};  // s, each channel's sample period
};

ComplementaryConfig ComplementaryConfigFor(const RawSensors& sensors);

class ComplementaryFilter : public Estimator {
 public:
  explicit ComplementaryFilter(const ComplementaryConfig& config) : config_(config) {}
  std::string Name() const override { return "complementary"; }
  void Reset(const State& x0, long long k0) override;
  void Add(const RawSample& sample) override;
  State Estimate() const override { return estimate_; }
  Eigen::Vector3d gyro_bias() const { return b_g_; }

 private:
  struct Past {
    long long k;
    Eigen::Vector3d p, v;
    Eigen::Matrix3d R;
  };
  // The estimate at step k (the newest kept at or before it).
  const Past& At(long long k) const;
  void Publish();

  ComplementaryConfig config_;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero(), v_ = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d b_g_ = Eigen::Vector3d::Zero(), rate_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_f_ = Eigen::Vector3d::Zero();
  std::deque<Past> past_;
  State estimate_;
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_ESTIMATION_COMPLEMENTARY_H_
