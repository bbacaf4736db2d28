// The MuJoCo 2.2.2 global callbacks of quadsim: rotor thrust and drag torque, BLDC motor
// dynamics (3.42), the rotor gyroscopic torque and the wind force, and the control hook.
//
// They read only the rotor actuators' prm arrays (written by QuadModel, tagged with
// rotor_params::kMagic), mjData and the RunContext pointer in d->userdata[0], so they are
// thread-safe and fast, and do nothing for actuators or models without the tag.
#include "plugin/callbacks.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>

#include "plugin/quad_model.h"
#include "plugin/rotor_params.h"

namespace quadsim {
namespace {

using namespace rotor_params;  // NOLINT: the layout constants

// Rotor i's speed [rad/s] for the gyroscopic term: bldc the state, ideal sqrt(max(ctrl, 0)).
inline mjtNum RotorSpeed(const mjModel* m, const mjData* d, int act_id, bool bldc) {
  if (bldc) return d->act[act_id - (m->nu - m->na)];
  const mjtNum s = d->ctrl[act_id];
  return s > 0 ? std::sqrt(s) : 0.0;
}

// The actuator carrying rotor index 0 of a quadsim model, or -1.
inline int HeaderActuator(const mjModel* m) {
  for (int i = 0; i < m->nu; ++i) {
    const mjtNum* g = m->actuator_gainprm + i * mjNGAIN;
    if (IsRotor(g) && g[kGainIndex] == 0.0) return i;
  }
  return -1;
}

// The run's context, or null when the model has no userdata slot for it.
inline RunContext* ContextOf(const mjModel* m, const mjData* d) {
  return m->nuserdata < 1 ? nullptr : GetContext(d);
}

// The run's rotor faults, or null (none, or no context).
inline const RotorFaults* FaultsOf(const mjModel* m, const mjData* d) {
  const RunContext* ctx = ContextOf(m, d);
  if (ctx == nullptr || ctx->faults == nullptr || ctx->faults->empty()) return nullptr;
  return ctx->faults;
}

// The rotor index (0..3) of rotor actuator `id`.
inline int RotorIndex(const mjModel* m, int id) {
  return static_cast<int>(m->actuator_gainprm[id * mjNGAIN + kGainIndex]);
}

// mjcb_act_dyn: bldc (3.42), V clamped to [0, V_max] (V_max: the battery's terminal voltage when
// the run has one), projected so Omega stays in [0, Omega_max].
mjtNum ActDyn(const mjModel* m, const mjData* d, int id) {
  const mjtNum* p = m->actuator_dynprm + id * mjNDYN;
  if (!IsRotor(p) || p[kDynMode] < 0.5) return 0.0;
  const mjtNum omega = d->act[id - (m->nu - m->na)];
  mjtNum v_max = p[kDynVMax];
  if (const RunContext* ctx = ContextOf(m, d); ctx != nullptr && ctx->supply_voltage >= 0.0) {
    v_max = ctx->supply_voltage;
  }
  const mjtNum v = std::min(std::max(d->ctrl[id], 0.0), v_max);
  mjtNum wd = -(p[kDynA0] + p[kDynA1] * omega + p[kDynA2] * omega * omega) + p[kDynD] * v;
  if (omega >= p[kDynOmegaMax] && wd > 0.0) wd = 0.0;
  if (omega <= 0.0 && wd < 0.0) wd = 0.0;
  const RotorFaults* faults = FaultsOf(m, d);
  if (faults != nullptr && faults->Frozen(RotorIndex(m, id), d->time)) wd = 0.0;  // stuck, dead
  return wd;
}

// mjcb_act_gain: rotors have gain 0 (force = bias). Unknown actuators: 0.
mjtNum ActGain(const mjModel*, const mjData*, int) { return 0.0; }

// mjcb_act_bias: the rotor force [N] along the site z axis: K_T*Omega^2 (bldc) or K_T*s (ideal).
mjtNum ActBias(const mjModel* m, const mjData* d, int id) {
  const mjtNum* p = m->actuator_biasprm + id * mjNBIAS;
  if (!IsRotor(p)) return 0.0;
  mjtNum force;
  if (p[kBiasMode] > 0.5) {
    const mjtNum omega = d->act[id - (m->nu - m->na)];
    force = p[kBiasKt] * omega * omega;
  } else {
    force = p[kBiasKt] * d->ctrl[id];
  }
  // loss eta(t) and dead rotors scale the actuator force: thrust and yaw reaction (gear) alike
  const RotorFaults* faults = FaultsOf(m, d);
  if (faults != nullptr) force *= faults->ThrustFactor(RotorIndex(m, id), d->time);
  return force;
}

// Aerodynamics (controller/aero/aero.h) at the subtree COM: the same function as the analytic
// plant's, fed with the MuJoCo state (COM velocity from the free joint's origin velocity and
// body rates) and the rotor speeds and thrusts the actuators apply.
void ApplyAero(const mjModel* m, mjData* d, const RunContext& ctx, const mjtNum* g, bool bldc,
               int body, int dof) {
  const QuadModel& q = *ctx.quad;
  const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> r_wb(d->xmat + 9 * body);
  const Eigen::Matrix3d r = r_wb;
  const Eigen::Vector3d w_B(d->qvel[dof], d->qvel[dof + 1], d->qvel[dof + 2]);
  const Eigen::Vector3d v_origin(d->qvel[dof - 3], d->qvel[dof - 2], d->qvel[dof - 1]);
  const Eigen::Vector3d v_com = v_origin + r * w_B.cross(q.com_B());
  const mjtNum* com = d->subtree_com + 3 * body;
  const Eigen::Vector3d p_com(com[0], com[1], com[2]);
  std::array<Eigen::Vector3d, 4> rotor_B;
  Eigen::Vector4d omega, thrust;
  for (int k = 0; k < 4; ++k) {
    const int a = static_cast<int>(g[kGainAct0 + k]);
    const int i = static_cast<int>(m->actuator_gainprm[a * mjNGAIN + kGainIndex]);
    rotor_B[i] = q.airframe().rotors[i].p_B;
    omega[i] = RotorSpeed(m, d, a, bldc);
    const mjtNum kt = m->actuator_biasprm[a * mjNBIAS + kBiasKt];
    thrust[i] = bldc ? kt * omega[i] * omega[i] : kt * d->ctrl[a];
    if (ctx.faults != nullptr && !ctx.faults->empty()) {
      // the analytic plant's order: K_T * (f_i s_i), with the speed of a dead rotor 0
      const mjtNum s = bldc ? omega[i] * omega[i] : d->ctrl[a];
      thrust[i] = kt * (s * ctx.faults->ThrustFactor(i, d->time));
      if (ctx.faults->Dead(i, d->time)) omega[i] = 0.0;
    }
  }
  const AeroWrench f = ctx.aero->Compute(d->time, p_com, v_com, r, w_B, rotor_B, omega, thrust);
  const Eigen::Vector3d torque_W = r * f.torque_B;
  mjtNum force[3] = {f.force_W.x(), f.force_W.y(), f.force_W.z()};
  mjtNum torque[3] = {torque_W.x(), torque_W.y(), torque_W.z()};
  mjtNum point[3] = {com[0], com[1], com[2]};
  mj_applyFT(m, d, force, torque, point, body, d->qfrc_passive);
}

// mjcb_passive: the closed loop's command of this stage first, then the rotor gyroscopic torque
// (sign corrected from (3.26)) on the free joint's (body-frame) angular dofs, the aerodynamics
// and the wind force m*D at the subtree COM.
void Passive(const mjModel* m, mjData* d) {
  const int h = HeaderActuator(m);
  if (h < 0) return;
  // MuJoCo 2.2.2 calls mjcb_passive (in mj_fwdVelocity) before mjcb_control at every stage, and
  // in ideal mode the rotor speed of the terms below is the command's, sqrt(ctrl): so the hook
  // writes this stage's command here, where the state it reads (qpos, qvel, act) is already the
  // stage's, and Control skips it. Otherwise they would use the previous stage's command while
  // the analytic plant uses the current one. Still one law evaluation per stage.
  if (RunContext* run = ContextOf(m, d); run != nullptr && run->hook != nullptr) {
    run->hook->Control(m, d);
    run->command_written = true;
  }
  const mjtNum* g = m->actuator_gainprm + h * mjNGAIN;
  const bool bldc = m->actuator_biasprm[h * mjNBIAS + kBiasMode] > 0.5;
  const int body = static_cast<int>(g[kGainBody]);
  const int dof = static_cast<int>(g[kGainDof]);
  const mjtNum j_r = g[kGainJr];
  const RotorFaults* faults = FaultsOf(m, d);
  mjtNum omega_r = 0.0;
  for (int k = 0; k < 4; ++k) {
    const int a = static_cast<int>(g[kGainAct0 + k]);
    // a dead rotor does not turn: no gyroscopic share
    if (faults != nullptr && faults->Dead(RotorIndex(m, a), d->time)) continue;
    omega_r += m->actuator_gainprm[a * mjNGAIN + kGainYawSign] * RotorSpeed(m, d, a, bldc);
  }
  // tau = +J_r Omega_r (w x e_z) = J_r Omega_r (Q, -P, 0), body frame: rotors with yaw reaction
  // +K_D Omega^2 spin about -z, so the rotors' momentum is -J_r Omega_r e_z (docs/physics.md)
  const mjtNum p_rate = d->qvel[dof], q_rate = d->qvel[dof + 1];
  d->qfrc_passive[dof] += j_r * omega_r * q_rate;
  d->qfrc_passive[dof + 1] += -j_r * omega_r * p_rate;

  const RunContext* ctx = ContextOf(m, d);
  if (ctx == nullptr) return;
  if (ctx->aero != nullptr && ctx->quad != nullptr) ApplyAero(m, d, *ctx, g, bldc, body, dof);
  if (ctx->disturbance == nullptr) return;
  const mjtNum* com = d->subtree_com + 3 * body;
  const Eigen::Vector3d accel =
      ctx->disturbance->Accel_W(d->time, Eigen::Vector3d(com[0], com[1], com[2]));
  const mjtNum mass = m->body_subtreemass[body];
  mjtNum force[3] = {mass * accel.x(), mass * accel.y(), mass * accel.z()};
  mjtNum torque[3] = {0, 0, 0};
  mjtNum point[3] = {com[0], com[1], com[2]};
  mj_applyFT(m, d, force, torque, point, body, d->qfrc_passive);
}

// mjcb_control: the closed loop, at every integrator stage, unless mjcb_passive already ran it
// for this stage (it does whenever MuJoCo computes the passive forces: see Passive).
void Control(const mjModel* m, mjData* d) {
  if (HeaderActuator(m) < 0) return;
  RunContext* ctx = ContextOf(m, d);
  if (ctx == nullptr || ctx->hook == nullptr) return;
  if (ctx->command_written) {
    ctx->command_written = false;
    return;
  }
  ctx->hook->Control(m, d);
}

std::mutex g_install_mutex;

}  // namespace

void InstallCallbacks() {
  std::lock_guard<std::mutex> lock(g_install_mutex);
  mjcb_act_dyn = ActDyn;
  mjcb_act_gain = ActGain;
  mjcb_act_bias = ActBias;
  mjcb_passive = Passive;
  mjcb_control = Control;
}

void UninstallCallbacks() {
  std::lock_guard<std::mutex> lock(g_install_mutex);
  mjcb_act_dyn = nullptr;
  mjcb_act_gain = nullptr;
  mjcb_act_bias = nullptr;
  mjcb_passive = nullptr;
  mjcb_control = nullptr;
}


void AttachContext(mjData* d, RunContext* ctx) {
  static_assert(sizeof(RunContext*) <= sizeof(mjtNum), "pointer must fit one mjtNum");
  std::memset(d->userdata, 0, sizeof(mjtNum));
  std::memcpy(d->userdata, &ctx, sizeof(ctx));
}

}  // namespace quadsim
