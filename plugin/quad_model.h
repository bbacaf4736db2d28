// The MuJoCo side of quadsim: a validated view of a quadrotor mjModel, the callbacks that add
// rotor thrust/drag, BLDC motor dynamics, the rotor gyroscopic torque and wind, and the
// per-run context that lets many mjData run at once in threads.
//
// MuJoCo 2.2.2 has no engine-plugin API, so the physics is wired through the global callbacks
// mjcb_act_dyn, mjcb_act_gain, mjcb_act_bias, mjcb_passive and mjcb_control. They read
// per-model parameters from the model (actuator prm arrays, named <custom><numeric>) and per-run
// state from mjData (act, userdata). See plugin/README.md for the parameter list.
#ifndef QUADSIM_PLUGIN_QUAD_MODEL_H_
#define QUADSIM_PLUGIN_QUAD_MODEL_H_

#include <array>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <mujoco/mujoco.h>

#include "controller/vehicle/airframe.h"
#include "controller/vehicle/analytic_plant.h"
#include "controller/vehicle/state.h"
#include "controller/wind/wind.h"

namespace quadsim {

// Thrown for a model quadsim cannot fly; the message names the file/element and the problem.
struct ModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Installs quadsim's mjcb_* callbacks and mju_user_error / mju_user_warning handlers
// (the error handler throws ModelError instead of calling exit). Idempotent, thread-safe.
// After a ModelError thrown out of mj_step/mj_forward the mjData is in an undefined state:
// call mj_resetData before using it again. See plugin/README.md.
void InstallCallbacks();
// Sets the five mjcb_* callbacks back to null (benchmarks of bare MuJoCo only). The error and
// warning handlers stay installed. Not to be called while any simulation runs.
void UninstallCallbacks();
// MuJoCo warnings (mju_warning) reported on the calling thread since the last call, oldest
// first. The handler also prints each one to stderr with a "MuJoCo warning:" prefix.
std::vector<std::string> TakeMujocoWarnings();

// Owns an mjModel loaded from MJCF and the Airframe read from it.
class QuadModel {
 public:
  // Loads and validates an MJCF file. Throws ModelError naming the file and element.
  static std::unique_ptr<QuadModel> Load(const std::string& path);
  // Loads from an MJCF string (tests). `name` is used in messages.
  static std::unique_ptr<QuadModel> LoadString(const std::string& xml, const std::string& name);
  // Deep copy (for per-run overrides such as mass).
  std::unique_ptr<QuadModel> Clone() const;
  ~QuadModel();

  const mjModel* model() const { return m_; }
  mjModel* mutable_model() { return m_; }
  // What the MJCF says: total mass and inertia about the COM (body + payload), rotor positions
  // relative to the COM, K_T, K_D, J_r, Omega_max, motor, mode.
  const Airframe& airframe() const { return airframe_; }

  // Overrides the airframe body's mass [kg] (the thesis's mass sweep: inertia kept), then
  // recomputes derived quantities and the Airframe.
  void SetMass(double mass_kg);
  // Switches the actuation mode (writes the model's parameters).
  void SetMode(ActuationMode mode);

  // File name or the name given to LoadString (used in messages).
  const std::string& name() const { return name_; }
  // Composite centre of mass of the quadrotor subtree in the body frame [m] (zero for the
  // plain airframe; below the frame origin with a payload).
  const Eigen::Vector3d& com_B() const { return com_B_; }
  // Index into d->act of rotor i's speed state (both modes; used in bldc mode).
  const std::array<int, 4>& act_adr() const { return act_adr_; }

  int body_id() const { return body_id_; }
  int qpos_adr() const { return qpos_adr_; }
  int qvel_adr() const { return qvel_adr_; }
  const std::array<int, 4>& actuator_ids() const { return actuator_ids_; }
  const std::array<int, 4>& site_ids() const { return site_ids_; }

 private:
  QuadModel() = default;
  void Refresh();  // validates the model and rebuilds airframe_; throws ModelError

  mjModel* m_ = nullptr;
  std::string name_;
  Airframe airframe_;
  int body_id_ = -1, qpos_adr_ = -1, qvel_adr_ = -1;
  std::array<int, 4> actuator_ids_{{-1, -1, -1, -1}};
  std::array<int, 4> site_ids_{{-1, -1, -1, -1}};
  std::array<int, 4> act_adr_{{-1, -1, -1, -1}};
  Eigen::Vector3d com_B_ = Eigen::Vector3d::Zero();
  bool mode_overridden_ = false;
  ActuationMode mode_override_ = ActuationMode::kIdeal;
};

// Called from mjcb_control at every integrator stage.
class ControlHook {
 public:
  virtual ~ControlHook() = default;
  virtual void Control(const mjModel* m, mjData* d) = 0;
};

// Per-run context, referenced from mjData userdata so callbacks can find it. Not owned.
struct RunContext {
  const QuadModel* quad = nullptr;
  const Disturbance* disturbance = nullptr;  // may be null
  ControlHook* hook = nullptr;               // may be null (open loop: ctrl set by caller)
};

// Stores/reads the context pointer in d->userdata (the model needs nuserdata >= 1).
void AttachContext(mjData* d, RunContext* ctx);
RunContext* GetContext(const mjData* d);

// Initial state: COM position p_W [m], ZYX Euler angles [rad], COM velocity v_W [m/s], body
// rates w_B [rad/s] and rotor speeds omega [rad/s]. bldc: act = omega, ctrl = the steady voltage
// of omega; ideal: ctrl = omega^2. Does not touch d->time; call mj_forward afterwards if derived
// quantities (xpos, subtree_com, ...) are needed before the first mj_step.
void SetInitialState(const QuadModel& quad, const State& x, const Eigen::Vector4d& omega,
                     mjData* d);
// Thesis state from mjData (free joint: world linear velocity, body angular velocity). p_W and
// v_W are those of the composite COM (computed from qpos/qvel, no mj_forward needed).
State ReadState(const QuadModel& quad, const mjData* d);
// Rotor speeds [rad/s]: bldc mode the act states; ideal mode sqrt(max(ctrl, 0)).
Eigen::Vector4d ReadRotorSpeeds(const QuadModel& quad, const mjData* d);
// Writes u (ideal: Omega_i^2; bldc: volts) into d->ctrl.
void WriteCommand(const QuadModel& quad, const ActuatorCommand& cmd, mjData* d);

}  // namespace quadsim

#endif  // QUADSIM_PLUGIN_QUAD_MODEL_H_
