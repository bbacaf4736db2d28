// The closed loop, without the plant: reference -> controller -> (T, tau) -> allocation ->
// actuator command. The MuJoCo control callback and the analytic simulation both drive it the
// same way, so the two plants see identical control.
//
// Calling contract (both runners follow it exactly):
//
//   loop.Reset();
//   for k = 0, 1, 2, ...:            // t_k = k * dt
//     x_k, omega_k = plant state at the START of step k
//     loop.CommitStep(t_k, x_k, omega_k);   // ONCE per step, BEFORE the step is integrated
//     integrate the step [t_k, t_k + dt]; at EVERY integrator stage (t_s, x_s, omega_s):
//       u_s = loop.Compute(t_s, x_s, omega_s, &log_s);
//
// CommitStep advances the controller's memory (the desired-angle differentiator) with the state
// at the start of the step, so every stage of step k uses the derivatives committed at t_k.
// Compute is const and may be called any number of times (it is also safe to call it from
// several threads on one loop, as long as CommitStep/Reset are not running concurrently).
// The log of the first stage of step k (t_s = t_k, x_s = x_k) is what a runner records as the
// sample at t_k. In MuJoCo: before each mj_step read (x_k, omega_k) from mjData, call
// CommitStep(d->time, x_k, omega_k), then mj_step; the plugin's control hook calls Compute at
// each stage (from mjcb_passive, before the forces that depend on the command).
#ifndef QUADSIM_CONTROLLER_FLIGHT_LOOP_H_
#define QUADSIM_CONTROLLER_FLIGHT_LOOP_H_

#include <cmath>
#include <functional>
#include <map>
#include <memory>
#include <string>

#include <Eigen/Dense>

#include "controller/abi/law_library.h"
#include "controller/vehicle/airframe.h"
#include "controller/vehicle/allocation.h"
#include "controller/vehicle/actuator.h"
#include "controller/control/controller.h"
#include "controller/control/gains.h"
#include "controller/vehicle/state.h"
#include "controller/trajectory/trajectory.h"

namespace quadsim {

// Flat string parameters (from a flat YAML map or `--set key=value`).
using ParamMap = std::map<std::string, std::string>;

// Everything one evaluation of the loop produced (for the time series and the metrics).
struct FlightLog {
  double t = 0.0;                                          // s
  Reference ref;                                           // p/v/a/psi of the reference
  Eigen::Vector3d euler_des = Eigen::Vector3d::Zero();     // rad, phi_des, theta_des, psi_des
  double thrust = 0.0;                                     // N, after the (4.53) clamp
  Eigen::Vector3d torque = Eigen::Vector3d::Zero();        // N m, after the (4.53) clamp
  Eigen::Vector4d squares = Eigen::Vector4d::Zero();       // rad^2/s^2, s_i = M^-1 [T, tau]
  Eigen::Vector4d omega_des = Eigen::Vector4d::Zero();     // rad/s, sqrt of the feasible s_i
  Eigen::Vector4d u = Eigen::Vector4d::Zero();             // the ActuatorCommand (rad^2/s^2 or V)
  bool valid = false;                                      // controller output valid
  Eigen::Vector3d sliding = Eigen::Vector3d::Zero();       // delta_x, delta_y, delta_z
  Eigen::Vector3d sliding_att = Eigen::Vector3d::Zero();   // delta_phi, delta_theta, delta_psi
};

// One recorded sample: the state at the start of step k and the controller's command of the
// step (controller/sim/flight.h, "Timing").
struct FlightSample {
  double t = 0.0;                                  // s
  State x;                                         // plant state at t (the true state)
  Eigen::Vector4d omega = Eigen::Vector4d::Zero(); // rad/s, rotor speeds at t
  FlightLog log;                                   // the evaluation the step flies (see flight.h)
  State measured;  // the state the controller read at t (= x without a sensor; docs/sensors.md)
  // With an estimating sensor stage (StateSensor::Report): its report on `measured`.
  bool estimated = false;
  EstimateReport estimate;
  // Per rotor, the fraction of the step's command (by stage weight) that asked for Omega^2 < 0
  // or Omega > Omega_max of the plant, and the fraction in which any rotor was; in [0, 1]. NaN
  // (a sample not made by the flight engine): the metrics take the flag of log.squares.
  Eigen::Vector4d saturated = Eigen::Vector4d::Constant(NAN);
  double saturated_any = NAN;
};

// What a FlightLoop is built from (see FlightLoop::Create).
struct FlightLoopConfig {
  // The control law and its gains and options (controller/control/gains.h), typed; Create
  // validates them. Default: BSMC with the thesis Table 5-2 gains.
  Gains gains;
  // A law loaded through the C ABI (controller/abi/law_library.h) flies instead of `gains`'s
  // when set, with these parameters (undeclared or out of bounds: Create refuses).
  std::shared_ptr<const LawLibrary> law;
  std::map<std::string, double> law_params;
  // Or a law built in code (the Python bindings' class): flies instead of both when set.
  std::function<std::unique_ptr<Controller>(const Airframe&)> make_controller;
  std::string trajectory = "setpoint";  // setpoint | circle | eight | helix | waypoints
  ParamMap trajectory_params;           // see controller/trajectory/trajectories.h
  // The airframe the CONTROLLER believes (mass told, inertia, K_T, ...). The plant may differ.
  Airframe airframe = Airframe::Thesis();
  ActuationConfig actuation;
};

class FlightLoop {
 public:
  // Takes ownership. `airframe` is the model the controller believes (it must be the one the
  // controller was built with); actuation.mode must match the plant's mode.
  FlightLoop(std::unique_ptr<Controller> controller, std::unique_ptr<Trajectory> trajectory,
             const Airframe& airframe, const ActuationConfig& actuation);

  // Builds controller and trajectory by name. Returns null and sets *error (naming the
  // parameter and what is wrong) on bad configuration.
  static std::unique_ptr<FlightLoop> Create(const FlightLoopConfig& config, std::string* error);

  // Clears the controller's memory for a new flight.
  void Reset();

  // One evaluation at an integrator stage: time t [s], state x, rotor speeds omega [rad/s].
  // No state change. Fills *log when non-null. Never returns non-finite values: on invalid
  // controller output (log->valid == false) the command is the controller's finite fallback.
  //  ideal: u_i = s_i (signed, unclipped), rad^2/s^2.
  //  bldc:  u_i = MotorVoltage(Omega_des_i, omega_i) in [0, V_max], V.
  ActuatorCommand Compute(double t, const State& x, const Eigen::Vector4d& omega,
                          FlightLog* log) const;

  // The actuator command of an evaluation already made (`log` from Compute, or InitialLog) at
  // rotor speeds omega [rad/s]: ideal: u_i = log.squares_i (what Compute returned); bldc: the
  // speed loop (the ESC) towards log.omega_des from omega, MotorVoltage as in Compute (equal to
  // Compute's command at the omega it was given).
  ActuatorCommand Actuate(const FlightLog& log, const Eigen::Vector4d& omega) const;

  // The evaluation that keeps the rotors at `omega` [rad/s] (a sampled controller's command
  // before its first, delayed, command arrives): squares omega^2, omega_des = omega clipped to
  // [0, omega_max], T and tau = M omega^2 (the allocation's inverse), valid, reference at t,
  // desired roll and pitch zero, sliding variables zero.
  FlightLog InitialLog(double t, const Eigen::Vector4d& omega) const;

  // Once per step, before the step starting at t [s] is integrated, with the state at t (with a
  // control_rate: once per controller sample, with the measured state).
  void CommitStep(double t, const State& x, const Eigen::Vector4d& omega);

  const Controller& controller() const { return *controller_; }
  Controller* mutable_controller() { return controller_.get(); }
  const Trajectory& trajectory() const { return *trajectory_; }
  const Airframe& airframe() const { return airframe_; }
  const ActuationConfig& actuation() const { return actuation_; }

 private:
  ActuatorCommand ComputeRotors(double t, const Reference& ref, const ControlOutput& out,
                                const Eigen::Vector4d& omega, FlightLog* log) const;

  std::unique_ptr<Controller> controller_;
  std::unique_ptr<Trajectory> trajectory_;
  Airframe airframe_;
  ActuationConfig actuation_;
  Eigen::Matrix4d allocation_;  // airframe_.Allocation(), inverted once (3.39)
  Eigen::Matrix4d mixer_;       // airframe_.Mixer(), for the wrench of a rotor-commanding law
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_FLIGHT_LOOP_H_
