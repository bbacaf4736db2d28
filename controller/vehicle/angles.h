// Angle helpers shared by the control law and the metrics (pure C++).
#ifndef QUADSIM_CONTROLLER_VEHICLE_ANGLES_H_
#define QUADSIM_CONTROLLER_VEHICLE_ANGLES_H_

#include <cmath>

namespace quadsim {

// a wrapped to [-pi, pi): the yaw error of the law and of the metrics. fmod(b, 2 pi) is b itself
// for 0 <= b < 2 pi (fmod is exact), so the usual case needs no libm call (both wrap at every
// stage or sample); the result is bit for bit the general path's.
inline double WrapAngle(double a) {
  const double two_pi = 2.0 * M_PI;
  const double b = a + M_PI;
  if (b >= 0.0 && b < two_pi) return b - M_PI;
  a = std::fmod(b, two_pi);
  if (a < 0.0) a += two_pi;
  return a - M_PI;
}

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_VEHICLE_ANGLES_H_
