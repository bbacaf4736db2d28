// Desired roll and pitch from the virtual controls (3.47)/(3.48), the attitude kinematics
// helpers of the attitude law (4.35), and the desired-angle differentiator (docs/control.md).
#ifndef QUADSIM_CONTROLLER_DESIRED_ANGLES_H_
#define QUADSIM_CONTROLLER_DESIRED_ANGLES_H_

#include <Eigen/Dense>

#include "controller/control/gains.h"

namespace quadsim {

// (3.43)/(3.44)/u_z: the thrust direction components of attitude (phi, theta, psi) [rad].
Eigen::Vector3d VirtualControls(const Eigen::Vector3d& euler);

struct DesiredAngles {
  double phi = 0.0;     // rad
  double theta = 0.0;   // rad
  bool clamped = false;  // the asin argument was outside [-1, 1]
};

// (3.47) phi_des = asin(clamp(U_x sin(psi) - U_y cos(psi), -1, 1)) and
// (3.48) theta_des = atan((U_x cos(psi) + U_y sin(psi)) / u_z), u_z > 0 (= cos(phi) cos(theta)).
DesiredAngles ComputeDesiredAngles(double u_x, double u_y, double psi, double u_z);

// d(T_M^-1)/dt for Euler angles `euler` and Euler rates `euler_dot` (derived analytically from
// (4.19); only phi_dot and theta_dot enter).
Eigen::Matrix3d EulerRateMatrixDot(const Eigen::Vector3d& euler, const Eigen::Vector3d& euler_dot);
// The same from sin/cos of phi (sp, cp) and theta (st, ct) computed by the caller.
Eigen::Matrix3d EulerRateMatrixDot(double sp, double cp, double st, double ct,
                                   const Eigen::Vector3d& euler_dot);

// Derivatives of (phi_des, theta_des), advanced once per step (Commit) and read at any stage.
//  backward: d1_k = (y_k - y_{k-1}) / dt_k, d2_k = (d1_k - d1_{k-1}) / dt_k, with y_{-1} = y_0 and
//            d1_{-1} = 0 (both derivatives are zero at the first commit).
//  filter:   x'' = wn^2 (y - x) - 2 zeta wn x', integrated over each step (RK4, substeps of at
//            most 0.1/wn) with y interpolated linearly from the previous to the newly committed
//            value; outputs x' and x'' (starts at x = y_0, x' = 0, so both derivatives are zero
//            at the first commit).
// A non-finite y is ignored (the last derivatives are kept).
class DesiredAngleDifferentiator {
 public:
  explicit DesiredAngleDifferentiator(const ControllerOptions& options = ControllerOptions());
  void Reset();
  // Commits the desired angles y [rad] computed from the state at the start of the step at t.
  void Commit(double t, const Eigen::Vector2d& y);
  bool initialized() const { return initialized_; }
  const Eigen::Vector2d& rate() const { return d1_; }    // rad/s
  const Eigen::Vector2d& accel() const { return d2_; }   // rad/s^2

 private:
  ControllerOptions options_;
  bool initialized_ = false;
  double t_prev_ = 0.0;
  Eigen::Vector2d y_prev_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d d1_ = Eigen::Vector2d::Zero(), d2_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d fx_ = Eigen::Vector2d::Zero(), fv_ = Eigen::Vector2d::Zero();  // filter state
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_DESIRED_ANGLES_H_
