#include "controller/vehicle/airframe.h"

#include <cmath>
#include <sstream>

namespace quadsim {

const char* ToString(ActuationMode mode) {
  return mode == ActuationMode::kBldc ? "bldc" : "ideal";
}

bool ParseActuationMode(const std::string& text, ActuationMode* mode) {
  if (text == "ideal") {
    *mode = ActuationMode::kIdeal;
    return true;
  }
  if (text == "bldc") {
    *mode = ActuationMode::kBldc;
    return true;
  }
  return false;
}

Airframe Airframe::Thesis() {
  Airframe a;
  const double l = a.arm_length;
  a.rotors[0] = {Eigen::Vector3d(l, 0, 0), +1.0};
  a.rotors[1] = {Eigen::Vector3d(0, -l, 0), -1.0};
  a.rotors[2] = {Eigen::Vector3d(-l, 0, 0), +1.0};
  a.rotors[3] = {Eigen::Vector3d(0, l, 0), -1.0};
  return a;
}

Airframe Airframe::ThesisX() {
  Airframe a = Thesis();
  const double c = a.arm_length / std::sqrt(2.0);
  a.rotors[0].p_B = Eigen::Vector3d(c, -c, 0);
  a.rotors[1].p_B = Eigen::Vector3d(-c, -c, 0);
  a.rotors[2].p_B = Eigen::Vector3d(-c, c, 0);
  a.rotors[3].p_B = Eigen::Vector3d(c, c, 0);
  return a;
}

double Airframe::VMax() const {
  return motor.v_max > 0.0 ? motor.v_max : motor.SteadyVoltage(omega_max);
}

double Airframe::HoverSpeed() const { return std::sqrt(mass * gravity / (4.0 * k_t)); }

Eigen::Matrix4d Airframe::Mixer() const {
  Eigen::Matrix4d m;
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d& p = rotors[i].p_B;
    // thrust k_t*s along body z at p: torque p x (0,0,k_t) = (p_y, -p_x, 0) * k_t
    m(0, i) = k_t;
    m(1, i) = k_t * p.y();
    m(2, i) = -k_t * p.x();
    m(3, i) = k_d * rotors[i].yaw_sign;
  }
  return m;
}

Eigen::Matrix4d Airframe::Allocation() const { return Mixer().inverse(); }

double Airframe::RelativeRotorSpeed(const Eigen::Vector4d& omega) const {
  double r = 0.0;
  for (int i = 0; i < 4; ++i) r += rotors[i].yaw_sign * omega[i];
  return r;
}

std::string Airframe::Validate() const {
  std::ostringstream err;
  if (!(mass > 0.0) || !std::isfinite(mass)) err << "mass must be > 0 (got " << mass << "); ";
  for (int i = 0; i < 3; ++i) {
    if (!(inertia[i] > 0.0)) err << "inertia[" << i << "] must be > 0 (got " << inertia[i] << "); ";
  }
  if (!(k_t > 0.0)) err << "k_t must be > 0 (got " << k_t << "); ";
  if (!(k_d > 0.0)) err << "k_d must be > 0 (got " << k_d << "); ";
  if (!(j_r >= 0.0)) err << "j_r must be >= 0 (got " << j_r << "); ";
  if (!(omega_max > 0.0)) err << "omega_max must be > 0 (got " << omega_max << "); ";
  if (!(arm_length > 0.0)) err << "arm_length must be > 0 (got " << arm_length << "); ";
  if (!(motor.d > 0.0)) err << "motor d must be > 0 (got " << motor.d << "); ";
  if (std::abs(Mixer().determinant()) < 1e-30) err << "rotor layout gives a singular mixer; ";
  std::string s = err.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

}  // namespace quadsim
