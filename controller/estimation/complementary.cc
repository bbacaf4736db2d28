#include "controller/estimation/complementary.h"

#include <cmath>

namespace quadsim {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

ComplementaryConfig ComplementaryConfigFor(const RawSensors& sensors) {
  ComplementaryConfig c;
  c.gravity = sensors.config().gravity;
  for (int ch = 0; ch < kNumRawChannels; ++ch) {
    const double rate = sensors.config().channel[ch].sensor.rate;
    // rate 0 = every plant step: the period is the step (it was 0 when the IMU's rate was 0
    // too, which switched every correction off)
    c.period[ch] = rate > 0 ? 1.0 / rate : sensors.dt();
  }
  c.horizon = sensors.max_latency() + sensors.imu_period();
  return c;
}

void ComplementaryFilter::Reset(const State& x0, long long k0) {
  p_ = x0.p_W;
  v_ = x0.v_W;
  R_ = RotationFromEuler(x0.euler);
  b_g_.setZero();
  rate_ = x0.w_B;
  last_f_ = R_.transpose() * Eigen::Vector3d(0, 0, config_.gravity);
  past_.clear();
  past_.push_back({k0, p_, v_, R_});
  estimate_ = x0;
}

const ComplementaryFilter::Past& ComplementaryFilter::At(long long k) const {
  for (auto it = past_.rbegin(); it != past_.rend(); ++it) {
    if (it->k <= k) return *it;
  }
  return past_.front();
}

void ComplementaryFilter::Add(const RawSample& s) {
  const double Tm = config_.period[s.channel];
  switch (s.channel) {
    case kRawAccel: {
      const double T = s.interval;
      const Eigen::Vector3d w = s.rate - b_g_;
      const Eigen::Matrix3d Rh = R_ * ExpSo3(0.5 * w * T);
      const Eigen::Vector3d a = Rh * s.value + Eigen::Vector3d(0, 0, -config_.gravity);
      p_ += v_ * T + 0.5 * a * T * T;
      v_ += a * T;
      R_ = R_ * ExpSo3(w * T);
      rate_ = s.rate;
      last_f_ = s.value;
      past_.push_back({s.k, p_, v_, R_});
      while (past_.size() > 1 && past_.front().k < s.k - config_.horizon) past_.pop_front();
      break;
    }
    case kRawMocapAttitude: {
      const Eigen::Vector3d e = LogSo3(At(s.k).R.transpose() * s.attitude);
      R_ = R_ * ExpSo3(config_.attitude_kp * Tm * e);
      b_g_ -= config_.gyro_bias_ki * Tm * e;
      break;
    }
    case kRawMocapPosition:
    case kRawGnssPosition: {
      const Eigen::Vector3d r = s.value - At(s.k).p;
      p_ += 2 * config_.position_zeta * config_.position_wn * Tm * r;
      v_ += config_.position_wn * config_.position_wn * Tm * r;
      break;
    }
    case kRawGnssVelocity:
      v_ += (1 - std::exp(-Tm / config_.velocity_tau)) * (s.value - At(s.k).v);
      break;
    case kRawBaro: {
      const double r = s.value[0] - At(s.k).p.z();
      p_.z() += 2 * config_.position_zeta * config_.position_wn * Tm * r;
      v_.z() += config_.position_wn * config_.position_wn * Tm * r;
      break;
    }
    case kRawMag: {
      const double e = std::remainder(s.value[0] - Heading(At(s.k).R), 2 * kPi);
      R_ = Eigen::AngleAxisd(config_.attitude_kp * Tm * e, Eigen::Vector3d::UnitZ()) * R_;
      // tilt from gravity, at the same rate (no mocap attitude in such a rig)
      const double fn = last_f_.norm();
      if (fn > 0) {
        const Eigen::Vector3d et = (last_f_ / fn).cross(R_.transpose() * Eigen::Vector3d::UnitZ());
        R_ = R_ * ExpSo3(config_.attitude_kp * Tm * et);
        b_g_ -= config_.gyro_bias_ki * Tm * et;
      }
      break;
    }
    default:
      break;
  }
  Publish();
}

void ComplementaryFilter::Publish() {
  const double psi_prev = estimate_.euler.z();
  estimate_.p_W = p_;
  estimate_.v_W = v_;
  estimate_.w_B = rate_ - b_g_;
  estimate_.euler = EulerFromRotation(R_);
  estimate_.euler.z() = psi_prev + std::remainder(estimate_.euler.z() - psi_prev, 2 * kPi);
}

}  // namespace quadsim
