#include "controller/vehicle/airframe.h"

#include <algorithm>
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

double Airframe::MixerConditionNumber() const {
  double r = 0.0;
  for (const Rotor& rotor : rotors) r += rotor.p_B.head<2>().norm() / 4.0;
  if (!(r > 0.0) || !(k_t > 0.0) || !(k_d > 0.0)) return INFINITY;
  Eigen::Matrix4d m = Mixer();
  m.row(0) /= k_t;
  m.row(1) /= k_t * r;
  m.row(2) /= k_t * r;
  m.row(3) /= k_d;
  if (!m.allFinite()) return INFINITY;
  const Eigen::Vector4d sv = Eigen::JacobiSVD<Eigen::Matrix4d>(m).singularValues();
  return sv[3] > 0.0 ? sv[0] / sv[3] : INFINITY;
}

double Airframe::MaxSteadyRotorSpeed() const {
  if (mode != ActuationMode::kBldc || !(motor.v_max > 0.0)) return omega_max;
  // a2 W^2 + a1 W + a0 - d V = 0, the larger root (a2 >= 0; linear when a2 = 0)
  const double c = motor.a0 - motor.d * motor.v_max;
  double w = omega_max;
  if (motor.a2 > 0.0) {
    w = (-motor.a1 + std::sqrt(motor.a1 * motor.a1 - 4.0 * motor.a2 * c)) / (2.0 * motor.a2);
  } else if (motor.a1 > 0.0) {
    w = -c / motor.a1;
  }
  return std::isfinite(w) ? std::clamp(w, 0.0, omega_max) : omega_max;
}

double Airframe::ThrustToWeight() const {
  const double w = MaxSteadyRotorSpeed();
  return 4.0 * k_t * w * w / (mass * gravity);
}

// Every check is relative to the vehicle's own scale. A similarity with every length and every
// mass multiplied by s, time and gravity kept, maps a valid airframe to a valid one with the
// same flight in units of its size: forces go as m*g ~ s, so K_T ~ s (Omega unchanged);
// torques as force x length ~ s^2, so K_D ~ s^2; inertias as m*l^2 ~ s^3, as is J_r; Omega_max
// and the motor constants a0, a1, a2, d (units of 1/s, 1/rad, V) are unchanged. Under it the
// normalised mixer, thrust-to-weight, the inertia ratios and the products-of-inertia ratio do not
// change, so neither does the verdict (tests/controller/test_airframe.cc, at s = 1e-3 and 1e3).
std::string Airframe::Validate() const {
  std::ostringstream err;
  auto finite_positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!finite_positive(mass)) err << "mass must be > 0 (got " << mass << "); ";
  bool inertia_ok = true;
  for (int i = 0; i < 3; ++i) {
    if (!finite_positive(inertia[i])) {
      err << "inertia[" << i << "] must be > 0 (got " << inertia[i] << "); ";
      inertia_ok = false;
    }
  }
  // A rigid body's principal moments satisfy I_a + I_b >= I_c (equality for a flat body);
  // relative tolerance 1e-9 for rounding in the input.
  if (inertia_ok) {
    for (int c = 0; c < 3; ++c) {
      const double a = inertia[(c + 1) % 3], b = inertia[(c + 2) % 3];
      if (a + b < inertia[c] * (1.0 - 1e-9)) {
        err << "inertia " << inertia.transpose()
            << " kg m^2 violates the triangle inequality (I_a + I_b >= I_c) of a rigid body; ";
        break;
      }
    }
  }
  if (!finite_positive(k_t)) err << "k_t must be > 0 (got " << k_t << "); ";
  if (!finite_positive(k_d)) err << "k_d must be > 0 (got " << k_d << "); ";
  if (!(std::isfinite(j_r) && j_r >= 0.0)) err << "j_r must be >= 0 (got " << j_r << "); ";
  if (!finite_positive(omega_max)) err << "omega_max must be > 0 (got " << omega_max << "); ";
  if (!finite_positive(arm_length)) err << "arm_length must be > 0 (got " << arm_length << "); ";
  if (!finite_positive(motor.d)) err << "motor d must be > 0 (got " << motor.d << "); ";
  if (!finite_positive(gravity)) err << "gravity must be > 0 (got " << gravity << "); ";
  // Dimensionless: at 1e6 the allocation keeps about ten of its sixteen digits; the plus and X
  // layouts give sqrt(2).
  const double cond = MixerConditionNumber();
  if (!(cond <= kMaxMixerCondition)) {
    err << "rotor layout gives a singular or ill-conditioned mixer (condition number of the "
           "normalised mixer "
        << cond << ", limit " << kMaxMixerCondition
        << "; check the rotor sites and their spin directions); ";
  }
  std::string s = err.str();
  if (s.size() >= 2) s.resize(s.size() - 2);
  return s;
}

std::string Airframe::HoverWarning() const {
  const double tw = ThrustToWeight();
  if (tw >= 1.0) return "";
  std::ostringstream os;
  os << "thrust-to-weight ratio " << tw << " < 1: the rotors give at most "
     << 4.0 * k_t * MaxSteadyRotorSpeed() * MaxSteadyRotorSpeed() << " N for a weight of "
     << mass * gravity << " N, the vehicle cannot hover";
  return os.str();
}

}  // namespace quadsim
