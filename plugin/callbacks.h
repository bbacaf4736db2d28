// The MuJoCo 2.2.2 global callbacks that add what MuJoCo does not model: rotor thrust K_T*Omega^2
// and drag torque +-K_D*Omega^2, the BLDC motor dynamics (3.42), the rotor gyroscopic torque and
// the wind force, the rotor faults (controller/vehicle/faults.h), and the control hook
// (mjcb_control). MuJoCo 2.2.2 has no engine-plugin API,
// so these are mjcb_act_dyn, mjcb_act_gain, mjcb_act_bias, mjcb_passive and mjcb_control. They
// read per-model parameters from the model (actuator prm arrays written by QuadModel) and
// per-run state from mjData (act, and userdata[0] = the RunContext), so many mjData can step
// at once in threads. plugin/ is the only code that sets mjcb_*.
#ifndef QUADSIM_PLUGIN_CALLBACKS_H_
#define QUADSIM_PLUGIN_CALLBACKS_H_

#include <cstring>

#include <mujoco/mujoco.h>

#include "controller/aero/aero.h"
#include "controller/vehicle/faults.h"
#include "controller/wind/wind.h"

namespace quadsim {

class QuadModel;

// Installs quadsim's five mjcb_* callbacks. Idempotent, thread-safe. (MuJoCo's error and warning
// handlers are installed only inside a MujocoScope, plugin/mujoco_scope.h.)
void InstallCallbacks();
// Sets the five mjcb_* callbacks back to null (benchmarks of bare MuJoCo only). Not to be
// called while any simulation runs.
void UninstallCallbacks();

// Called once at every integrator stage, before the forces that depend on the command: from
// mjcb_passive (which MuJoCo 2.2.2 calls first), or from mjcb_control when the passive stage
// did not run.
class ControlHook {
 public:
  virtual ~ControlHook() = default;
  virtual void Control(const mjModel* m, mjData* d) = 0;
};

// Per-run context, referenced from mjData userdata so callbacks can find it. Not owned.
struct RunContext {
  const QuadModel* quad = nullptr;
  const Disturbance* disturbance = nullptr;  // may be null
  const Aerodynamics* aero = nullptr;        // may be null (no aerodynamics: the thesis mode)
  ControlHook* hook = nullptr;               // may be null (open loop: ctrl set by caller)
  // may be null (no faults). Loss, dead and bldc stuck act in the callbacks at the stage time;
  // an ideal-mode stuck rotor also needs its command held (StuckLatch, MujocoPlant::Control).
  const RotorFaults* faults = nullptr;
  // V, the bldc motors' voltage limit for the current step instead of the model's V_max: the
  // battery's terminal voltage (controller/vehicle/battery.h). < 0: V_max.
  double supply_voltage = -1.0;
  // Set by mjcb_passive when it ran the hook for the current stage, cleared by mjcb_control
  // (which then does not run it again). Internal to plugin/callbacks.cc.
  bool command_written = false;
};

// Stores/reads the context pointer in d->userdata (the model needs nuserdata >= 1). GetContext
// is inline: the callbacks read it several times per integrator stage (ActBias once per rotor),
// where an out-of-line call costs more than the read.
void AttachContext(mjData* d, RunContext* ctx);
inline RunContext* GetContext(const mjData* d) {
  RunContext* ctx = nullptr;
  std::memcpy(&ctx, d->userdata, sizeof(ctx));
  return ctx;
}

}  // namespace quadsim

#endif  // QUADSIM_PLUGIN_CALLBACKS_H_
