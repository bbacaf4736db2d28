// The analytic plant (3.40)/(3.42) behind the flight engine's Plant interface: classic RK4 with
// the command evaluated at each of the four stages.
#ifndef QUADSIM_CONTROLLER_SIM_ANALYTIC_FLIGHT_PLANT_H_
#define QUADSIM_CONTROLLER_SIM_ANALYTIC_FLIGHT_PLANT_H_

#include "controller/sim/plant.h"
#include "controller/vehicle/analytic_plant.h"
#include "controller/wind/wind.h"

namespace quadsim {

class AnalyticFlightPlant : public Plant {
 public:
  // `wind` may be null; it must outlive the plant.
  explicit AnalyticFlightPlant(const Airframe& airframe, const Disturbance* wind = nullptr,
                               const Aerodynamics* aero = nullptr)
      : plant_(airframe, wind, aero) {}

  const Airframe& airframe() const override { return plant_.airframe(); }
  void Reset(const State& x, const Eigen::Vector4d& omega) override {
    x_.body = x;
    x_.omega = omega;
  }
  State state() const override { return x_.body; }
  Eigen::Vector4d rotor_speeds() const override { return x_.omega; }
  void Step(double t, double dt, StageControl* control) override {
    plant_.StepRK4(
        t, dt,
        [control](double ts, const PlantState& xs) {
          return control->AtStage(ts, xs.body, xs.omega);
        },
        &x_);
  }
  // The full plant state (body and rotor speeds) now.
  const PlantState& plant_state() const { return x_; }

 private:
  AnalyticPlant plant_;
  PlantState x_;
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_SIM_ANALYTIC_FLIGHT_PLANT_H_
