// The analytic plant (3.40)/(3.42) behind the flight engine's Plant interface: classic RK4 with
// the command evaluated at each of the four stages. With a battery (bldc only) the supply is
// solved after each step from its effective draw (the stage-weighted command, StageDraw) and is
// the motors' V_max over the next step (controller/vehicle/battery.h).
#ifndef QUADSIM_CONTROLLER_SIM_ANALYTIC_FLIGHT_PLANT_H_
#define QUADSIM_CONTROLLER_SIM_ANALYTIC_FLIGHT_PLANT_H_

#include <memory>
#include <stdexcept>

#include "controller/sim/plant.h"
#include "controller/vehicle/analytic_plant.h"
#include "controller/vehicle/battery.h"
#include "controller/wind/wind.h"

namespace quadsim {

class AnalyticFlightPlant : public Plant {
 public:
  // `wind`, `aero` and `faults` may be null; they must outlive the plant. `battery` (copied;
  // null: the ideal supply V_max) needs bldc actuation: throws std::invalid_argument otherwise
  // or when it is invalid.
  explicit AnalyticFlightPlant(const Airframe& airframe, const Disturbance* wind = nullptr,
                               const Aerodynamics* aero = nullptr,
                               const RotorFaults* faults = nullptr,
                               const BatteryConfig* battery = nullptr)
      : plant_(airframe, wind, aero, faults),
        faults_(faults != nullptr && !faults->empty() ? faults : nullptr) {
    if (battery != nullptr) {
      if (airframe.mode != ActuationMode::kBldc) {
        throw std::invalid_argument("a battery needs bldc actuation");
      }
      battery_ = std::make_unique<Battery>(*battery, airframe);
    }
  }

  const Airframe& airframe() const override { return plant_.airframe(); }
  // The flight starts at t = 0 (the engine's clock).
  void Reset(const State& x, const Eigen::Vector4d& omega) override {
    x_.body = x;
    x_.omega = omega;
    t_ = 0.0;
    latch_.Reset();
    if (battery_) battery_->Reset();
  }
  State state() const override { return x_.body; }
  // Dead rotors report 0 (the motor state is frozen, the rotor does not turn).
  Eigen::Vector4d rotor_speeds() const override {
    return faults_ != nullptr ? faults_->Speeds(t_, x_.omega) : x_.omega;
  }
  void Step(double t, double dt, StageControl* control) override {
    if (faults_ == nullptr && !battery_) {
      plant_.StepRK4(
          t, dt,
          [control](double ts, const PlantState& xs) {
            return control->AtStage(ts, xs.body, xs.omega);
          },
          &x_);
    } else {
      // the controller reads the speeds the rotors turn at; in ideal mode a stuck rotor holds
      // its command (controller/vehicle/faults.h), in stage order as MujocoPlant does
      const bool ideal = plant_.airframe().mode == ActuationMode::kIdeal;
      bool first = true;
      Eigen::Vector4d speeds0 = Eigen::Vector4d::Zero();  // the rotor speeds at the step's start
      if (battery_) {
        plant_.set_supply_voltage(battery_->VoltageLimit());
        draw_.Begin(Rk4StageWeights());
      }
      plant_.StepRK4(
          t, dt,
          [&](double ts, const PlantState& xs) {
            const Eigen::Vector4d speeds = faults_ ? faults_->Speeds(ts, xs.omega) : xs.omega;
            ActuatorCommand c = control->AtStage(ts, xs.body, speeds);
            if (faults_ && ideal) c = latch_.Apply(*faults_, ts, c);
            if (battery_) {
              if (first) speeds0 = speeds;
              draw_.Add(SupplyCommand(ts, c));
            }
            first = false;
            return c;
          },
          &x_);
      if (battery_) battery_->Step(draw_.Effective(), speeds0, dt);
    }
    t_ = t + dt;
  }
  const Battery* battery() const override { return battery_.get(); }
  const std::vector<double>& stage_weights() const override { return Rk4StageWeights(); }
  // The full plant state (body and rotor speeds) now.
  const PlantState& plant_state() const { return x_; }

 private:
  // The motor voltages the pack feeds: a dead rotor's motor draws nothing.
  Eigen::Vector4d SupplyCommand(double t, const ActuatorCommand& c) const {
    Eigen::Vector4d u = c.u;
    for (int i = 0; i < 4; ++i) {
      if (faults_ != nullptr && faults_->Dead(i, t)) u[i] = 0.0;
    }
    return u;
  }

  AnalyticPlant plant_;
  const RotorFaults* faults_;  // null: none
  PlantState x_;
  double t_ = 0.0;  // s, time of x_
  StuckLatch latch_;
  std::unique_ptr<Battery> battery_;  // null: the ideal supply
  StageDraw draw_;                    // the step's effective draw, for the battery
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_SIM_ANALYTIC_FLIGHT_PLANT_H_
