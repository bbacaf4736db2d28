#include "controller/vehicle/allocation.h"

#include <algorithm>
#include <cmath>

namespace quadsim {

const char* ToString(AllocationMode mode) {
  return mode == AllocationMode::kPrioritized ? "prioritized" : "clip";
}

bool ParseAllocationMode(const std::string& text, AllocationMode* mode) {
  if (text == "clip") {
    *mode = AllocationMode::kClip;
  } else if (text == "prioritized") {
    *mode = AllocationMode::kPrioritized;
  } else {
    return false;
  }
  return true;
}

Eigen::Vector4d AllocateSquares(const Airframe& airframe, double thrust,
                                const Eigen::Vector3d& torque) {
  return airframe.Allocation() * Eigen::Vector4d(thrust, torque.x(), torque.y(), torque.z());
}

Eigen::Vector4d FeasibleSquares(const Airframe& airframe, double thrust,
                                const Eigen::Vector3d& torque, AllocationMode mode) {
  return FeasibleSquares(airframe, airframe.Allocation(), thrust, torque, mode);
}

Eigen::Vector4d FeasibleSquares(const Airframe& airframe, const Eigen::Matrix4d& alloc,
                                double thrust, const Eigen::Vector3d& torque,
                                AllocationMode mode) {
  const double s_max = airframe.omega_max * airframe.omega_max;
  const Eigen::Vector4d s1 = alloc * Eigen::Vector4d(thrust, torque.x(), torque.y(), torque.z());
  if (mode == AllocationMode::kClip) return s1.cwiseMax(0.0).cwiseMin(s_max);
  // s(f) = s0 + f d, f in [0, 1]: the largest feasible f
  const Eigen::Vector4d s0 = alloc * Eigen::Vector4d(thrust, torque.x(), torque.y(), 0.0);
  const Eigen::Vector4d d = s1 - s0;
  const double eps = 1e-9 * s_max;
  if ((s0.array() < -eps).any() || (s0.array() > s_max + eps).any()) {
    return s0.cwiseMax(0.0).cwiseMin(s_max);
  }
  double f = 1.0;
  for (int i = 0; i < 4; ++i) {
    if (d[i] > 0.0) f = std::min(f, (s_max - s0[i]) / d[i]);
    if (d[i] < 0.0) f = std::min(f, (0.0 - s0[i]) / d[i]);
  }
  f = std::clamp(f, 0.0, 1.0);
  return (s0 + f * d).cwiseMax(0.0).cwiseMin(s_max);
}

double MotorVoltage(const Airframe& airframe, double k_omega, double omega_des, double omega) {
  const MotorParams& m = airframe.motor;
  const double v = (m.a0 + m.a1 * omega + m.a2 * omega * omega + k_omega * (omega_des - omega)) / m.d;
  if (!std::isfinite(v)) return 0.0;
  return std::clamp(v, 0.0, airframe.VMax());
}

}  // namespace quadsim
