// MuJoCo with quadsim's callbacks behind the flight engine's Plant interface
// (controller/sim/plant.h). The only place outside tests/ that calls mj_step.
//
// Thread safety: each MujocoPlant owns its mjData; many may step at once in threads (the
// callbacks find their run through mjData userdata, see plugin/README.md).
#ifndef QUADSIM_PLUGIN_MUJOCO_PLANT_H_
#define QUADSIM_PLUGIN_MUJOCO_PLANT_H_

#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "controller/sim/plant.h"
#include "controller/vehicle/battery.h"
#include "controller/wind/wind.h"
#include "plugin/mujoco_scope.h"
#include "plugin/quad_model.h"

namespace quadsim {

class MujocoPlant : public Plant, private ControlHook {
 public:
  // `quad` (the model as flown: mass, mode, integrator, timestep set) and `wind` (may be null)
  // must outlive the plant. Installs the callbacks. Throws ModelError if mjData cannot be made.
  // `faults` (may be null) likewise. `battery` (copied; null: the model's V_max) needs bldc
  // actuation: std::invalid_argument otherwise. Its supply is solved after each step from the
  // step's effective draw (the stage commands with stage_weights(), StageDraw) and is the motors'
  // V_max over the next step (RunContext::supply_voltage), as in AnalyticFlightPlant.
  MujocoPlant(const QuadModel* quad, const Disturbance* wind, const Aerodynamics* aero = nullptr,
              const RotorFaults* faults = nullptr, const BatteryConfig* battery = nullptr);
  ~MujocoPlant() override;
  MujocoPlant(const MujocoPlant&) = delete;
  MujocoPlant& operator=(const MujocoPlant&) = delete;

  const Airframe& airframe() const override { return quad_->airframe(); }
  void Reset(const State& x, const Eigen::Vector4d& omega) override;
  // ReadState, remembered with the free joint's qpos/qvel it was read from: the first stage of the
  // step that follows sees the same numbers and reuses it instead of reading it again.
  State state() const override;
  // bldc: the motor states. ideal (no rotor state): the speeds sqrt(max(s_i, 0)) of the first
  // stage's command of the last step (dead rotors 0), which the controller also reads at every
  // stage of the next step: the analytic plant's convention (PlantState::omega), so that both
  // plants feed the law's gyroscopic term the same Omega_r.
  Eigen::Vector4d rotor_speeds() const override;
  // d->time = t, then one mj_step (dt must be the model's timestep); the control hook
  // (plugin/callbacks.h: from mjcb_passive, before the forces that need the command) calls
  // control->AtStage at every stage of the model's integrator.
  void Step(double t, double dt, StageControl* control) override;
  // The model's integrator: mjINT_RK4 (MuJoCo's classic tableau, b = 1/6, 1/3, 1/3, 1/6, with
  // the control hook at each of its four stages) or one stage (Euler, implicit).
  const std::vector<double>& stage_weights() const override;
  // MuJoCo's own instability warnings (bad qpos/qvel/qacc) since Reset.
  bool Unstable(std::string* reason) const override;
  const Battery* battery() const override { return battery_.get(); }

  const mjModel* model() const { return quad_->model(); }
  mjData* data() { return d_; }

 private:
  void Control(const mjModel* m, mjData* d) override;
  int Warnings() const;
  Eigen::Vector4d IdealSpeeds(double t) const;  // ideal_omega_ with the faults at t

  MujocoScope scope_;  // quadsim's MuJoCo handlers for the plant's whole life
  const QuadModel* quad_;
  RunContext ctx_;
  mjData* d_ = nullptr;
  StageControl* control_ = nullptr;
  StuckLatch latch_;  // ideal mode: commands held by stuck rotors (controller/vehicle/faults.h)
  std::unique_ptr<Battery> battery_;  // null: the ideal supply
  StageDraw draw_;                    // the step's effective draw, for the battery
  Eigen::Vector4d draw_omega_ = Eigen::Vector4d::Zero();  // the rotor speeds at the step's start
  bool first_stage_ = false;          // the next Control is the step's first stage
  double t_ = 0.0;                    // s, the engine's time of the state (after Reset: 0)
  // ideal mode: the rotor speeds of this step (the last step's first-stage command) and of the
  // next (this step's first-stage command); see rotor_speeds()
  Eigen::Vector4d ideal_omega_ = Eigen::Vector4d::Zero(), next_ideal_omega_ = Eigen::Vector4d::Zero();
  int warnings0_ = 0;
  // The last state() and the free joint's qpos (7) and qvel (6) it was read from.
  mutable State last_state_;
  mutable mjtNum last_qpos_[7] = {}, last_qvel_[6] = {};
  mutable bool last_valid_ = false;
};

}  // namespace quadsim

#endif  // QUADSIM_PLUGIN_MUJOCO_PLANT_H_
