// Airframe parameters shared by the analytic plant, the controllers and the MuJoCo plugin.
//
// One struct holds every physical parameter of the vehicle (thesis Table 5-1 by default). The
// plugin fills it from an mjModel (quadsim::QuadModel), so the controller and the analytic plant
// see exactly what the MJCF says. Units are SI; angles in radians.
#ifndef QUADSIM_CONTROLLER_AIRFRAME_H_
#define QUADSIM_CONTROLLER_AIRFRAME_H_

#include <array>
#include <string>

#include <Eigen/Dense>

namespace quadsim {

// How rotor commands become forces (docs/actuation.md).
enum class ActuationMode {
  kIdeal,  // commanded s_i = Omega_i^2 acts exactly (may be negative), no motor lag
  kBldc,   // each rotor speed is the BLDC state (3.42), driven by a clamped voltage
};

// "ideal" or "bldc".
const char* ToString(ActuationMode mode);
// Parses "ideal" / "bldc"; returns false on anything else.
bool ParseActuationMode(const std::string& text, ActuationMode* mode);

// First-order BLDC motor model (3.42): dOmega/dt = -(a0 + a1*Omega + a2*Omega^2) + d*V.
struct MotorParams {
  double a0 = 189.63;   // rad/s^2, solid friction term
  double a1 = 6.0612;   // 1/s, linear (back-EMF) term
  double a2 = 0.0122;   // 1/rad, quadratic (load) term
  double d = 280.19;    // rad/(s^2 V), voltage gain
  double v_max = 0.0;   // V, supply limit; <= 0 means "steady voltage at omega_max"

  // dOmega/dt [rad/s^2] at speed omega [rad/s] and voltage v [V] (no clamping).
  double OmegaDot(double omega, double v) const {
    return -(a0 + a1 * omega + a2 * omega * omega) + d * v;
  }
  // Voltage [V] that holds speed omega [rad/s] steady.
  double SteadyVoltage(double omega) const {
    return (a0 + a1 * omega + a2 * omega * omega) / d;
  }
};

// One rotor: where it is and which way its drag torque acts.
struct Rotor {
  Eigen::Vector3d p_B = Eigen::Vector3d::Zero();  // m, rotor hub in the body frame (from COM)
  double yaw_sign = 1.0;  // +1: reaction torque +K_D*Omega^2 about body z; -1: the opposite
};

// Largest condition number of the normalised mixer (Airframe::MixerConditionNumber) accepted.
constexpr double kMaxMixerCondition = 1e6;

struct Airframe {
  double mass = 1.5;  // kg, total (body + payload)
  Eigen::Vector3d inertia = Eigen::Vector3d(3.8278e-3, 3.8278e-3, 7.1345e-4);  // kg m^2, about COM
  double arm_length = 0.5;  // m, l in (3.24)/(4.53)
  std::array<Rotor, 4> rotors;
  double k_t = 2.9842e-5;  // N/(rad/s)^2, thrust constant K_T
  double k_d = 3.232e-7;   // N m/(rad/s)^2, drag-torque constant K_D
  double j_r = 2.8385e-5;  // kg m^2, rotor inertia J_r
  double omega_max = 400.0 * 3.14159265358979323846;  // rad/s
  MotorParams motor;
  ActuationMode mode = ActuationMode::kIdeal;
  double gravity = 9.81;  // m/s^2

  // Thesis Table 5-1, plus configuration of docs/physics.md (rotor 1 at +x, 2 at -y, 3 at -x, 4 at +y).
  static Airframe Thesis();
  // The same vehicle in X configuration: rotors at 45 degrees between the body axes.
  static Airframe ThesisX();

  // Supply voltage limit [V]: motor.v_max, or the steady voltage at omega_max when unset.
  double VMax() const;
  // (4.53) limits.
  double ThrustMax() const { return 4.0 * k_t * omega_max * omega_max; }           // N
  double RollPitchTorqueMax() const { return k_t * arm_length * omega_max * omega_max; }  // N m
  double YawTorqueMax() const { return 2.0 * k_d * omega_max * omega_max; }        // N m
  // Rotor speed [rad/s] at which four equal rotors carry the weight.
  double HoverSpeed() const;

  // Mixer M from the rotor geometry: [T, tau_phi, tau_theta, tau_psi] = M * [Omega_i^2].
  // For the plus layout this is (3.38).
  Eigen::Matrix4d Mixer() const;
  // Allocation M^-1: [Omega_i^2] = M^-1 * [T, tau]. For the plus layout this is (3.39).
  Eigen::Matrix4d Allocation() const;
  // Signed rotor relative speed Omega_r = sum_i yaw_sign_i * Omega_i, as in (3.20).
  double RelativeRotorSpeed(const Eigen::Vector4d& omega) const;

  // Condition number (largest / smallest singular value) of the normalised mixer: rows divided
  // by K_T, K_T*r, K_T*r and K_D with r the mean horizontal rotor distance from the COM, so it is
  // dimensionless and the same for a vehicle of any size (sqrt(2) for the plus and X layouts).
  // Infinite when singular.
  double MixerConditionNumber() const;
  // Maximum thrust over weight, ThrustMax() / (m g), with the rotor speed limited to
  // MaxSteadyRotorSpeed() in bldc mode.
  double ThrustToWeight() const;
  // The highest rotor speed [rad/s] the actuation can hold: omega_max, or in bldc mode the steady
  // speed at VMax() when that is lower.
  double MaxSteadyRotorSpeed() const;

  // Empty when valid, else a message naming the offending field. Every check is relative to the
  // vehicle's own scale (grams to tens of kilograms give the same verdict for the same shape;
  // tests/controller/test_airframe.cc scales an airframe by 1e-3 and 1e3).
  std::string Validate() const;
  // Empty when the vehicle can hover, else why not (thrust-to-weight below 1). Not an error: the
  // run flies and reports it (metrics.json airframe_warnings).
  std::string HoverWarning() const;
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_AIRFRAME_H_
