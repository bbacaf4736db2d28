#include "plugin/mujoco_plant.h"

#include <cstring>
#include <stdexcept>

namespace quadsim {

MujocoPlant::MujocoPlant(const QuadModel* quad, const Disturbance* wind, const Aerodynamics* aero,
                         const RotorFaults* faults, const BatteryConfig* battery)
    : quad_(quad) {
  if (battery != nullptr) {
    if (quad_->airframe().mode != ActuationMode::kBldc) {
      throw std::invalid_argument("a battery needs bldc actuation");
    }
    battery_ = std::make_unique<Battery>(*battery, quad_->airframe());
  }
  InstallCallbacks();
  d_ = mj_makeData(quad_->model());
  if (d_ == nullptr) throw ModelError(quad_->name() + ": mj_makeData failed");
  ctx_.quad = quad_;
  ctx_.disturbance = wind;
  ctx_.aero = aero;
  ctx_.faults = faults != nullptr && !faults->empty() ? faults : nullptr;
  ctx_.hook = this;
  AttachContext(d_, &ctx_);
}

MujocoPlant::~MujocoPlant() {
  if (d_ != nullptr) mj_deleteData(d_);
}

void MujocoPlant::Reset(const State& x, const Eigen::Vector4d& omega) {
  SetInitialState(*quad_, x, omega, d_);
  if (battery_) {
    battery_->Reset();
    ctx_.supply_voltage = battery_->VoltageLimit();
  }
  last_valid_ = false;
  latch_.Reset();
  t_ = 0.0;
  ideal_omega_ = next_ideal_omega_ = omega;
  warnings0_ = Warnings();
}

void MujocoPlant::Step(double t, double dt, StageControl* control) {
  if (dt != quad_->model()->opt.timestep) {
    throw std::runtime_error("MujocoPlant: step " + std::to_string(dt) +
                             " s differs from the model's timestep");
  }
  d_->time = t;
  control_ = control;
  first_stage_ = true;
  if (battery_) {
    ctx_.supply_voltage = battery_->VoltageLimit();  // the last step's supply
    draw_.Begin(stage_weights());
  }
  mj_step(quad_->model(), d_);
  control_ = nullptr;
  ideal_omega_ = next_ideal_omega_;
  t_ = t + dt;
  if (battery_) battery_->Step(draw_.Effective(), draw_omega_, dt);
}

const std::vector<double>& MujocoPlant::stage_weights() const {
  return quad_->model()->opt.integrator == mjINT_RK4 ? Rk4StageWeights() : EulerStageWeights();
}

State MujocoPlant::state() const {
  std::memcpy(last_qpos_, d_->qpos + quad_->qpos_adr(), sizeof last_qpos_);
  std::memcpy(last_qvel_, d_->qvel + quad_->qvel_adr(), sizeof last_qvel_);
  last_state_ = ReadState(*quad_, d_);
  last_valid_ = true;
  return last_state_;
}

void MujocoPlant::Control(const mjModel*, mjData* d) {
  if (control_ == nullptr) return;  // mj_forward outside Step: keep the last command
  // ReadState is a function of these 13 numbers (and of the model): the same bits give the same
  // state, so the first stage reuses the state Fly read at the start of the step. Exact.
  const bool same =
      last_valid_ &&
      std::memcmp(last_qpos_, d->qpos + quad_->qpos_adr(), sizeof last_qpos_) == 0 &&
      std::memcmp(last_qvel_, d->qvel + quad_->qvel_adr(), sizeof last_qvel_) == 0;
  const bool ideal = quad_->airframe().mode == ActuationMode::kIdeal;
  const Eigen::Vector4d omega = ideal ? IdealSpeeds(d->time) : ReadRotorSpeeds(*quad_, d);
  const ActuatorCommand cmd =
      control_->AtStage(d->time, same ? last_state_ : ReadState(*quad_, d), omega);
  if (ideal) {
    // a stuck rotor holds the square of its first command at or after the fault
    const ActuatorCommand applied =
        ctx_.faults != nullptr ? latch_.Apply(*ctx_.faults, d->time, cmd) : cmd;
    if (first_stage_) next_ideal_omega_ = applied.u.cwiseMax(0.0).cwiseSqrt();
    first_stage_ = false;
    WriteCommand(*quad_, applied, d);
    return;
  }
  if (battery_) {
    // the step's draw, stage by stage (a dead rotor's motor draws nothing)
    Eigen::Vector4d u = cmd.u;
    for (int i = 0; i < 4; ++i) {
      if (ctx_.faults != nullptr && ctx_.faults->Dead(i, d->time)) u[i] = 0.0;
    }
    if (first_stage_) draw_omega_ = omega;
    draw_.Add(u);
  }
  first_stage_ = false;
  WriteCommand(*quad_, cmd, d);
}

Eigen::Vector4d MujocoPlant::IdealSpeeds(double t) const {
  return ctx_.faults != nullptr ? ctx_.faults->Speeds(t, ideal_omega_) : ideal_omega_;
}

Eigen::Vector4d MujocoPlant::rotor_speeds() const {
  return quad_->airframe().mode == ActuationMode::kIdeal ? IdealSpeeds(t_)
                                                         : ReadRotorSpeeds(*quad_, d_);
}

int MujocoPlant::Warnings() const {
  return d_->warning[mjWARN_BADQACC].number + d_->warning[mjWARN_BADQPOS].number +
         d_->warning[mjWARN_BADQVEL].number;
}

bool MujocoPlant::Unstable(std::string* reason) const {
  if (Warnings() == warnings0_) return false;
  *reason = "MuJoCo reported an unstable simulation (bad qpos/qvel/qacc)";
  return true;
}

}  // namespace quadsim
