// The plant interface of the one flight engine (controller/sim/flight.h). Two implementations:
// AnalyticFlightPlant (controller/sim/analytic_flight_plant.h, the analytic plant (3.40)/(3.42))
// and MujocoPlant (plugin/mujoco_plant.h, MuJoCo with quadsim's callbacks).
#ifndef QUADSIM_CONTROLLER_SIM_PLANT_H_
#define QUADSIM_CONTROLLER_SIM_PLANT_H_

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "controller/vehicle/actuator.h"
#include "controller/vehicle/airframe.h"
#include "controller/vehicle/battery.h"
#include "controller/vehicle/state.h"

namespace quadsim {

// The command source of one step: called by the plant at every integrator stage with the
// stage's time t [s], body state x and rotor speeds omega [rad/s].
class StageControl {
 public:
  virtual ~StageControl() = default;
  virtual ActuatorCommand AtStage(double t, const State& x, const Eigen::Vector4d& omega) = 0;
};

// What the controller reads instead of the true state (controller/sensors/; null in FlightSpec =
// a perfect sensor, the true state). The engine calls Reset once per flight, then Measure once
// per step k (t = k * dt), before the step, for k = 0 .. N (the final sample too), with the TRUE
// state at t. Returns what the controller reads at t: sample-and-hold, latency, noise and bias
// are the sensor's business. Used only with a control_rate (the law is then evaluated on it at
// its sample instants); the rotor speeds the controller reads (bldc speed loop) stay the true
// ones, the ESC's.
//
// A stage that estimates (an estimator on raw sensors, controller/estimation/estimator.h) also
// reports what it knows of its estimate at the last Measure (Report, an EstimateReport of
// controller/vehicle/state.h): the engine logs it with the sample (FlightSample::estimate) and
// the metrics sum it up (docs/metrics.md).

class StateSensor {
 public:
  virtual ~StateSensor() = default;
  virtual void Reset() = 0;
  virtual State Measure(long long k, double t, const State& x_true) = 0;
  // The report on the last Measure; false (and *out untouched) for a stage that does not
  // estimate (the measured-state sensor of controller/sensors/).
  virtual bool Report(EstimateReport* out) const {
    (void)out;
    return false;
  }
};

// The stage weights of the integrators the plants use.
inline const std::vector<double>& Rk4StageWeights() {
  static const std::vector<double> kWeights = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
  return kWeights;
}
inline const std::vector<double>& EulerStageWeights() {
  static const std::vector<double> kWeights = {1.0};
  return kWeights;
}

class Plant {
 public:
  virtual ~Plant() = default;
  // The vehicle as the plant flies it (mass, inertia, rotor constants, actuation mode).
  virtual const Airframe& airframe() const = 0;
  // Puts the plant at rest-or-moving state x with rotor speeds omega [rad/s].
  virtual void Reset(const State& x, const Eigen::Vector4d& omega) = 0;
  // The state and rotor speeds [rad/s] at the start of the next step.
  virtual State state() const = 0;
  virtual Eigen::Vector4d rotor_speeds() const = 0;
  // Integrates [t, t + dt], calling control->AtStage at every integrator stage (first stage at
  // (t, state(), rotor_speeds())). Throws std::runtime_error on an internal failure.
  virtual void Step(double t, double dt, StageControl* control) = 0;
  // The weights b_s of the integrator's stages, in the order Step calls AtStage (they sum to 1):
  // the step's effective command is sum_s b_s u_s (what the logs show). Classic RK4:
  // 1/6, 1/3, 1/3, 1/6; explicit Euler: 1.
  virtual const std::vector<double>& stage_weights() const = 0;
  // True (with the reason) once the plant itself reports the integration unstable; the engine
  // then ends the flight as diverged. The analytic plant never does.
  virtual bool Unstable(std::string* reason) const {
    (void)reason;
    return false;
  }
  // The battery the plant flies (bldc), its supply at the start of the last step; null for the
  // ideal supply. The engine ends the flight battery_depleted when it reports Depleted.
  virtual const Battery* battery() const { return nullptr; }
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_SIM_PLANT_H_
