#include "controller/control/desired_angles.h"

#include <algorithm>
#include <cmath>

namespace quadsim {

Eigen::Vector3d VirtualControls(const Eigen::Vector3d& euler) {
  const double sp = std::sin(euler.x()), cp = std::cos(euler.x());
  const double st = std::sin(euler.y()), ct = std::cos(euler.y());
  const double ss = std::sin(euler.z()), cs = std::cos(euler.z());
  return Eigen::Vector3d(cs * st * cp + ss * sp, ss * st * cp - cs * sp, ct * cp);
}

DesiredAngles ComputeDesiredAngles(double u_x, double u_y, double psi, double u_z) {
  DesiredAngles d;
  const double s = std::sin(psi), c = std::cos(psi);
  const double arg = u_x * s - u_y * c;
  d.clamped = arg > 1.0 || arg < -1.0;
  d.phi = std::asin(std::clamp(arg, -1.0, 1.0));
  d.theta = std::atan((u_x * c + u_y * s) / u_z);
  return d;
}

Eigen::Matrix3d EulerRateMatrixDot(const Eigen::Vector3d& euler,
                                   const Eigen::Vector3d& euler_dot) {
  return EulerRateMatrixDot(std::sin(euler.x()), std::cos(euler.x()), std::sin(euler.y()),
                            std::cos(euler.y()), euler_dot);
}

Eigen::Matrix3d EulerRateMatrixDot(double sp, double cp, double st, double ct,
                                   const Eigen::Vector3d& euler_dot) {
  const double tt = st / ct, sec2 = 1.0 / (ct * ct);
  const double pd = euler_dot.x(), td = euler_dot.y();
  Eigen::Matrix3d m;
  // d/dt of [1, sp tt, cp tt; 0, cp, -sp; 0, sp/ct, cp/ct]
  m << 0.0, cp * tt * pd + sp * sec2 * td, -sp * tt * pd + cp * sec2 * td,  //
      0.0, -sp * pd, -cp * pd,                                               //
      0.0, (cp * pd) / ct + sp * st * sec2 * td, (-sp * pd) / ct + cp * st * sec2 * td;
  return m;
}

DesiredAngleDifferentiator::DesiredAngleDifferentiator(const ControllerOptions& options)
    : options_(options) {}

void DesiredAngleDifferentiator::Reset() {
  initialized_ = false;
  t_prev_ = 0.0;
  y_prev_.setZero();
  d1_.setZero();
  d2_.setZero();
  fx_.setZero();
  fv_.setZero();
}

void DesiredAngleDifferentiator::Commit(double t, const Eigen::Vector2d& y) {
  if (!y.allFinite() || !std::isfinite(t)) return;  // keep the last good derivatives
  if (!initialized_) {
    initialized_ = true;
    t_prev_ = t;
    y_prev_ = y;
    d1_.setZero();
    d2_.setZero();
    fx_ = y;
    fv_.setZero();
    return;
  }
  const double dt = t - t_prev_;
  if (!(dt > 0.0)) {
    // a repeated commit at the same time: nothing to advance
    return;
  }
  if (options_.differentiator == DifferentiatorType::kBackward) {
    const Eigen::Vector2d d1 = (y - y_prev_) / dt;
    d2_ = (d1 - d1_) / dt;
    d1_ = d1;
  } else {
    // x'' = wn^2 (u(s) - x) - 2 zeta wn x', u linear from y_prev to y over the step (a first-
    // order hold: a held y would lead by dt/2 and its staircase ripple, amplified by the
    // derivative, costs ~0.3 % of x'); RK4 in substeps of at most 0.1/wn
    const double wn = options_.filter_wn, z = options_.filter_zeta;
    const int n = std::max(1, static_cast<int>(std::ceil(dt * wn / 0.1 - 1e-9)));
    const double h = dt / n;
    const Eigen::Vector2d y0 = y_prev_, slope = (y - y_prev_) / dt;
    auto f = [&](double s, const Eigen::Vector2d& x, const Eigen::Vector2d& v,
                 Eigen::Vector2d* dx, Eigen::Vector2d* dv) {
      *dx = v;
      *dv = wn * wn * (y0 + slope * s - x) - 2.0 * z * wn * v;
    };
    for (int i = 0; i < n; ++i) {
      const double s = i * h;
      Eigen::Vector2d k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v;
      f(s, fx_, fv_, &k1x, &k1v);
      f(s + 0.5 * h, fx_ + 0.5 * h * k1x, fv_ + 0.5 * h * k1v, &k2x, &k2v);
      f(s + 0.5 * h, fx_ + 0.5 * h * k2x, fv_ + 0.5 * h * k2v, &k3x, &k3v);
      f(s + h, fx_ + h * k3x, fv_ + h * k3v, &k4x, &k4v);
      fx_ += h / 6.0 * (k1x + 2.0 * k2x + 2.0 * k3x + k4x);
      fv_ += h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    }
    d1_ = fv_;
    d2_ = wn * wn * (y - fx_) - 2.0 * z * wn * fv_;
  }
  t_prev_ = t;
  y_prev_ = y;
}

}  // namespace quadsim
