// Rigid-body state of the quadrotor in the thesis's conventions (docs/physics.md).
#ifndef QUADSIM_CONTROLLER_STATE_H_
#define QUADSIM_CONTROLLER_STATE_H_

#include <cmath>

#include <Eigen/Dense>

namespace quadsim {

using Vector12d = Eigen::Matrix<double, 12, 1>;

// World frame z up. Euler angles ZYX: R_WB = Rz(psi) * Ry(theta) * Rx(phi) (3.12).
struct State {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();    // m, position of the COM in the world frame
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();    // m/s, COM velocity in the world frame
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();    // rad/s, body rates P, Q, R (body frame)
  Eigen::Vector3d euler = Eigen::Vector3d::Zero();  // rad, phi, theta, psi

  // The thesis state vector (3.36): [X, Xd, Y, Yd, Z, Zd, P, Q, R, phi, theta, psi].
  Vector12d ToThesisVector() const {
    Vector12d x;
    x << p_W.x(), v_W.x(), p_W.y(), v_W.y(), p_W.z(), v_W.z(), w_B.x(), w_B.y(), w_B.z(),
        euler.x(), euler.y(), euler.z();
    return x;
  }
  static State FromThesisVector(const Vector12d& x) {
    State s;
    s.p_W << x[0], x[2], x[4];
    s.v_W << x[1], x[3], x[5];
    s.w_B << x[6], x[7], x[8];
    s.euler << x[9], x[10], x[11];
    return s;
  }
  bool AllFinite() const {
    // v - v is +0 for a finite v and NaN otherwise: the sum is 0 exactly when all twelve are
    // finite (one pass; the law and the metrics check at every stage)
    return (p_W - p_W).sum() + (v_W - v_W).sum() + (w_B - w_B).sum() + (euler - euler).sum() ==
           0.0;
  }
};

// R_WB from ZYX Euler angles (phi, theta, psi), (3.12).
inline Eigen::Matrix3d RotationFromEuler(const Eigen::Vector3d& euler) {
  return (Eigen::AngleAxisd(euler.z(), Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(euler.y(), Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(euler.x(), Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// ZYX Euler angles (phi, theta, psi) of R_WB; theta in [-pi/2, pi/2], phi and psi in (-pi, pi].
inline Eigen::Vector3d EulerFromRotation(const Eigen::Matrix3d& r) {
  const double theta = std::asin(std::max(-1.0, std::min(1.0, -r(2, 0))));
  const double phi = std::atan2(r(2, 1), r(2, 2));
  const double psi = std::atan2(r(1, 0), r(0, 0));
  return Eigen::Vector3d(phi, theta, psi);
}

// T_M^-1 of (3.15): euler_dot = T_M^-1 * w_B.
inline Eigen::Matrix3d EulerRateFromBodyRate(const Eigen::Vector3d& euler) {
  const double sp = std::sin(euler.x()), cp = std::cos(euler.x());
  const double tt = std::tan(euler.y()), ct = std::cos(euler.y());
  Eigen::Matrix3d m;
  m << 1, sp * tt, cp * tt, 0, cp, -sp, 0, sp / ct, cp / ct;
  return m;
}

// T_M of (3.14): w_B = T_M * euler_dot.
inline Eigen::Matrix3d BodyRateFromEulerRate(const Eigen::Vector3d& euler) {
  const double sp = std::sin(euler.x()), cp = std::cos(euler.x());
  const double st = std::sin(euler.y()), ct = std::cos(euler.y());
  Eigen::Matrix3d m;
  m << 1, 0, -st, 0, cp, ct * sp, 0, -sp, ct * cp;
  return m;
}

// What a state estimator reports of its estimate (controller/sim/plant.h, StateSensor::Report).
struct EstimateReport {
  // 1 sigma of the estimate's error [p_W (3) m, v_W (3) m/s, attitude error angles (3) rad,
  // body frame: R_true = R_est Exp(dtheta)]; NaN where the estimator keeps no covariance.
  Eigen::Matrix<double, 9, 1> sigma = Eigen::Matrix<double, 9, 1>::Constant(NAN);
  // The normalised estimation error squared of those 9 against the true state Measure was
  // given, e^T P^-1 e (chi-square with 9 degrees of freedom for a consistent filter); NaN
  // without a covariance.
  double nees = NAN;
  long long gated = 0;  // measurements the estimator's innovation gate refused so far
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_STATE_H_
