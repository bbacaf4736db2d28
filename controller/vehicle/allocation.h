// From a wrench command (T, tau) to rotor commands: allocation (3.39) and the BLDC motor speed
// loop (docs/actuation.md). Pure functions of the Airframe the controller believes.
#ifndef QUADSIM_CONTROLLER_ALLOCATION_H_
#define QUADSIM_CONTROLLER_ALLOCATION_H_

#include <string>

#include <Eigen/Dense>

#include "controller/vehicle/airframe.h"

namespace quadsim {

// How s = M^-1 [T, tau] becomes feasible rotor speeds in bldc mode.
enum class AllocationMode {
  kClip,         // Omega_des^2 = clamp(s_i, 0, Omega_max^2) per rotor
  kPrioritized,  // keep T and roll/pitch, give up yaw first (scale tau_psi), then clip
};

// "clip" / "prioritized".
const char* ToString(AllocationMode mode);
bool ParseAllocationMode(const std::string& text, AllocationMode* mode);

// Actuation configuration of a FlightLoop.
struct ActuationConfig {
  ActuationMode mode = ActuationMode::kIdeal;
  AllocationMode allocation = AllocationMode::kClip;  // bldc only
  // Motor speed loop gain k_omega [1/s]: V = (a0 + a1 W + a2 W^2 + k_omega (W_des - W)) / d.
  // With the exact feedforward this gives dW/dt = k_omega (W_des - W) until V saturates.
  double k_omega = 50.0;
};

// Signed rotor squares s = Allocation() * [T, tau] [rad^2/s^2] (3.39), not clipped.
Eigen::Vector4d AllocateSquares(const Airframe& airframe, double thrust,
                                const Eigen::Vector3d& torque);

// Feasible Omega_des^2 in [0, Omega_max^2] per rotor for a wrench command.
//  kClip: clamp(s_i, 0, Omega_max^2).
//  kPrioritized: the yaw torque is scaled by the largest factor f in [0, 1] that keeps every
//  s_i inside [0, Omega_max^2] (s is linear in f, so f is exact); if even zero yaw is infeasible
//  the zero-yaw squares are clipped per rotor.
Eigen::Vector4d FeasibleSquares(const Airframe& airframe, double thrust,
                                const Eigen::Vector3d& torque, AllocationMode mode);
// The same with the allocation matrix airframe.Allocation() computed by the caller (once).
Eigen::Vector4d FeasibleSquares(const Airframe& airframe, const Eigen::Matrix4d& allocation,
                                double thrust, const Eigen::Vector3d& torque,
                                AllocationMode mode);

// Motor speed loop (docs/actuation.md): voltage [V] in [0, V_max] that drives speed omega [rad/s] towards
// omega_des [rad/s] through the motor model (3.42) of the airframe.
double MotorVoltage(const Airframe& airframe, double k_omega, double omega_des, double omega);

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_ALLOCATION_H_
