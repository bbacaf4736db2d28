// The parameter layout quadsim writes into a rotor actuator's prm arrays (QuadModel) and the
// callbacks read (plugin/callbacks.cc). Internal to plugin/.
#ifndef QUADSIM_PLUGIN_ROTOR_PARAMS_H_
#define QUADSIM_PLUGIN_ROTOR_PARAMS_H_

#include <mujoco/mujoco.h>

namespace quadsim {
namespace rotor_params {

// Marker in slot 9 of dynprm/gainprm/biasprm of a quadsim rotor actuator. An arbitrary value no
// hand-written MJCF would use.
constexpr double kMagic = 7.31e7 + 0.0271828;
constexpr int kSlotMagic = 9;

// actuator_dynprm layout of a rotor.
constexpr int kDynA0 = 0, kDynA1 = 1, kDynA2 = 2, kDynD = 3, kDynVMax = 4, kDynOmegaMax = 5,
              kDynMode = 6;
// actuator_gainprm layout of a rotor (the gain itself is 0: the bias carries the force).
constexpr int kGainIndex = 0, kGainBody = 1, kGainDof = 2, kGainJr = 3, kGainAct0 = 4,
              kGainYawSign = 8;
// actuator_biasprm layout of a rotor.
constexpr int kBiasKt = 0, kBiasMode = 1;

inline bool IsRotor(const mjtNum* prm) { return prm[kSlotMagic] == kMagic; }

}  // namespace rotor_params
}  // namespace quadsim

#endif  // QUADSIM_PLUGIN_ROTOR_PARAMS_H_
