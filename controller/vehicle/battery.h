// The battery of bldc mode (docs/actuation.md, "Battery"): a pack whose terminal voltage falls
// with its state of charge and its current, and which is the motors' supply limit V_max.
//
//   V = n_cells * OCV(SoC) - R_int * I          terminal voltage [V]
//   I = sum_i (V_i / V) * i_i                     pack current [A]: each motor current i_i
//                                                 referred to the pack through its ESC's duty
//                                                 V_i / V (a lossless ESC: V * I = sum V_i * i_i)
//   i_i = (V_i - k_e * Omega_i) / R_m            motor current (3.42 read as a DC motor)
//   V_i = clamp(u_i, 0, V)                        motor voltage: the command, limited by the pack
//   dSoC/dt = -I / (3600 * capacity_Ah)           coulomb counting
//
// (3.42), Omega_dot = -(a0 + a1 Omega + a2 Omega^2) + d V, is the DC motor J_r Omega_dot =
// k_t i - friction - load with i = (V - k_e Omega) / R_m and k_t = k_e (SI): then d = k_e /
// (J_r R_m) and the back-EMF term is d k_e Omega. Reading all of a1 as back-EMF (friction is a0,
// the propeller load a2 ~ K_D / J_r) gives k_e = a1 / d and R_m = a1 / (J_r d^2); for the thesis
// motor 0.02163 V s/rad and 2.72 ohm, 2.22 A per motor at hover (1.5 kg). A motor whose
// electrical power would be negative (braking) returns nothing to the pack (no regeneration).
//
// Pure C++: the analytic plant and the MuJoCo plant call the same functions (VoltageLimit before
// a step, Step after it with the step's effective draw, StageDraw), so both fly the same supply,
// and a flight's battery columns can be rebuilt from its logged rows (docs/actuation.md).
#ifndef QUADSIM_CONTROLLER_VEHICLE_BATTERY_H_
#define QUADSIM_CONTROLLER_VEHICLE_BATTERY_H_

#include <string>
#include <vector>

#include <Eigen/Dense>

#include "controller/vehicle/airframe.h"

namespace quadsim {

// One point of an open-circuit curve: state of charge [0..1] and the voltage of ONE cell [V].
struct OcvPoint {
  double soc;
  double volts;
};

// The shipped LiPo cell curve: the open-circuit voltage fit of Chen and Rincon-Mora (2006) for a
// lithium-polymer cell (TCL PL-383562, 850 mAh), tabulated at 23 states of charge (denser near
// empty where the curve bends); 2.654 V empty, 4.103 V full. Source: M. Chen, G. A.
// Rincon-Mora, "Accurate electrical battery model capable of predicting runtime and I-V
// performance", IEEE Trans. Energy Conversion 21(2):504-511, 2006:
//   V_oc(SoC) = -1.031 exp(-35 SoC) + 3.685 + 0.2156 SoC - 0.1178 SoC^2 + 0.3201 SoC^3.
const std::vector<OcvPoint>& LipoCellOcv();

struct BatteryConfig {
  int cells = 6;               // cells in series
  double capacity_ah = 1.0;    // Ah
  double r_internal = 0.0;     // ohm, of the whole pack
  double soc0 = 1.0;           // state of charge at t = 0, in (0, 1]
  std::vector<OcvPoint> ocv = LipoCellOcv();  // per cell; soc strictly increasing
  // The flight ends battery_depleted when the terminal voltage falls below cells * cutoff_volts
  // or, when cutoff_soc > 0, the state of charge below cutoff_soc (instead of the voltage);
  // always when the charge is used up (SoC <= 0).
  double cutoff_volts = 3.3;   // V per cell, under load
  double cutoff_soc = 0.0;     // 0: the voltage cutoff applies

  // Empty when usable, else "FIELD: problem" (FIELD as in the scenario's battery map).
  std::string Validate() const;
};

// The motor's electrical constants implied by (3.42) (see the file comment).
struct MotorElectrics {
  double k_e = 0.0;  // V s/rad, back-EMF (and torque) constant: a1 / d
  double r = 0.0;    // ohm, winding resistance: a1 / (J_r d^2)
  static MotorElectrics From(const MotorParams& motor, double j_r);
  // Motor current [A] at voltage v [V] and speed omega [rad/s].
  double Current(double v, double omega) const { return (v - k_e * omega) / r; }
};

// The supply at one instant.
struct SupplyPoint {
  double soc = 1.0;      // state of charge
  double voltage = 0.0;  // V, terminal voltage (the motors' V_max)
  double current = 0.0;  // A, pack current
};

class Battery {
 public:
  // `config` must be valid (BatteryConfig::Validate) and the airframe's motor must have a1, d
  // and J_r > 0; throws std::invalid_argument otherwise.
  Battery(const BatteryConfig& config, const Airframe& airframe);

  const BatteryConfig& config() const { return config_; }
  const MotorElectrics& motor() const { return motor_; }

  // Open-circuit voltage of ONE cell [V]: linear interpolation of the table, held at the end
  // values outside it.
  double CellOcv(double soc) const;
  // Terminal voltage and pack current at state of charge soc with motor commands u [V] and rotor
  // speeds omega [rad/s]: the largest root V in (0, E] of V^2 - E V + R_int P(V) = 0, E =
  // cells * CellOcv(soc), P(V) = sum max(V_i i_i, 0) with V_i = clamp(u_i, 0, V) (piecewise
  // quadratic in V, solved exactly piece by piece from the top); then I = P(V) / V, so that
  // V = E - R_int I. Non-finite commands count as 0 V.
  SupplyPoint Solve(double soc, const Eigen::Vector4d& u, const Eigen::Vector4d& omega) const;
  // State of charge after dt [s] at constant current [A].
  double SocAfter(double soc, double current, double dt) const {
    return soc - current * dt / (3600.0 * config_.capacity_ah);
  }

  // --- per flight, in this order each step (both plants)
  // soc = soc0, and the supply before any step: the open-circuit voltage, no current.
  void Reset();
  // Before a step: the motors' V_max over it, the terminal voltage of the last step's draw
  // (step_start().voltage; before any step the open-circuit voltage). A step's draw is known
  // once its stages ran, so the limit follows it one step later (1 ms; docs/actuation.md).
  double VoltageLimit() const { return start_.voltage; }
  // After a step of dt [s], with its effective draw: u [V] the stage-weighted mean of the motor
  // commands (StageDraw: what the flight's log shows as u; a dead rotor's 0) and omega [rad/s]
  // the rotor speeds at its start. Solves the supply at the state of charge of the step's start
  // (step_start()) and moves the charge by -I dt / (3600 C) (explicit Euler at the plant step;
  // docs/actuation.md says why).
  void Step(const Eigen::Vector4d& u, const Eigen::Vector4d& omega, double dt);
  // The supply of the last step: the state of charge at its start, the terminal voltage and
  // current of its draw. Before any step: soc0 at the open-circuit voltage, no current.
  const SupplyPoint& step_start() const { return start_; }
  // State of charge now (after the last step).
  double soc() const { return soc_; }
  // True (with the reason) when the supply of the last step's start is below the cutoff.
  bool Depleted(std::string* reason) const;

 private:
  BatteryConfig config_;
  MotorElectrics motor_;
  double soc_ = 1.0;
  SupplyPoint start_;
};

// The effective motor command of one step, for the battery: the stage-weighted mean
// sum_s b_s u_s of the commands of its integrator stages (b: Plant::stage_weights), computed as
// the flight's log computes its u (controller/sim/flight.cc: the same sums in the same order; the
// first stage's command when every stage gave the same; rescaled by the weights seen when the
// plant called fewer stages), so that the logged u of a row is the draw the battery saw.
class StageDraw {
 public:
  void Begin(const std::vector<double>& weights) {
    weights_ = &weights;
    stage_ = 0;
    used_ = 0.0;
    sum_.setZero();
    varies_ = false;
  }
  void Add(const Eigen::Vector4d& u) {
    const double w = stage_ < static_cast<int>(weights_->size()) ? (*weights_)[stage_] : 0.0;
    if (stage_ == 0) {
      first_ = u;
    } else if (u != first_) {
      varies_ = true;
    }
    ++stage_;
    used_ += w;
    sum_ += w * u;
  }
  Eigen::Vector4d Effective() const {
    if (stage_ == 0) return Eigen::Vector4d::Zero();
    if (!varies_) return first_;
    const double c = stage_ == static_cast<int>(weights_->size()) ? 1.0 : 1.0 / used_;
    return c * sum_;
  }

 private:
  const std::vector<double>* weights_ = nullptr;
  int stage_ = 0;
  double used_ = 0.0;
  Eigen::Vector4d sum_ = Eigen::Vector4d::Zero(), first_ = Eigen::Vector4d::Zero();
  bool varies_ = false;
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_VEHICLE_BATTERY_H_
