// What the controller hands a plant, per rotor (the control loop and both plants share it).
#ifndef QUADSIM_CONTROLLER_VEHICLE_ACTUATOR_H_
#define QUADSIM_CONTROLLER_VEHICLE_ACTUATOR_H_

#include <Eigen/Dense>

namespace quadsim {

// ideal mode: u_i = s_i = Omega_i^2 [rad^2/s^2], applied as thrust K_T*s_i (may be negative);
// bldc mode:  u_i = motor voltage [V], clamped to [0, V_max] by the plant.
struct ActuatorCommand {
  Eigen::Vector4d u = Eigen::Vector4d::Zero();
};

}  // namespace quadsim

#endif  // QUADSIM_CONTROLLER_VEHICLE_ACTUATOR_H_
