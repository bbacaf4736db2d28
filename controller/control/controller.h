// The controller interface shared by BSMC, SMC and BSC (thesis chapter 4, docs/control.md).
#ifndef QUADSIM_CONTROLLER_CONTROLLER_H_
#define QUADSIM_CONTROLLER_CONTROLLER_H_

#include <string>

#include <Eigen/Dense>

#include "controller/vehicle/airframe.h"
#include "controller/vehicle/state.h"
#include "controller/trajectory/trajectory.h"

namespace quadsim {

// Output of one controller evaluation.
struct ControlOutput {
  bool valid = false;           // false: non-finite input or T <= 0 where it divides
  double thrust = 0.0;          // N, after the (4.53) clamp
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();      // N m, tau_phi, tau_theta, tau_psi (clamped)
  Eigen::Vector3d euler_des = Eigen::Vector3d::Zero();   // rad, phi_des, theta_des, psi_des
  Eigen::Vector3d sliding = Eigen::Vector3d::Zero();     // delta_x, delta_y, delta_z (diagnostics)
  Eigen::Vector3d sliding_att = Eigen::Vector3d::Zero(); // delta_phi, delta_theta, delta_psi
  // A law may command the rotors instead of the wrench (controller/abi/quadsim_law.h): then
  // `squares` holds Omega_i^2 [rad^2/s^2] and thrust/torque are ignored by the flight loop.
  bool rotors = false;
  Eigen::Vector4d squares = Eigen::Vector4d::Zero();
};

class Controller {
 public:
  virtual ~Controller() = default;
  // "bsmc", "smc" or "bsc" (or a loaded law's name).
  virtual std::string Name() const = 0;
  // Clears internal state (differentiators) for a new flight.
  virtual void Reset() = 0;
  // Evaluates the law at time t [s] for state x, reference r and rotor speeds omega [rad/s]
  // (for the gyroscopic term). Does not change internal state: it is called at every
  // integrator stage.
  virtual ControlOutput Compute(double t, const State& x, const Reference& r,
                                const Eigen::Vector4d& omega) const = 0;
  // Advances internal state (desired-angle differentiators) once per integration step, with
  // the state at the start of the step that begins at time t.
  virtual void CommitStep(double t, const State& x, const Reference& r,
                          const Eigen::Vector4d& omega) = 0;
  // True (and *reason, naming the law) once the law failed in a way that must end the flight
  // with status "diverged" (the engine's rule, controller/sim/flight.h), e.g. a loaded library
  // or a Python law returned a non-finite command or threw. Reset clears it.
  virtual bool Fault(std::string* /*reason*/) const { return false; }
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_CONTROLLER_H_
