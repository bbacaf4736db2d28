# Beyond the thesis (issue 12): a take-off from the floor to 1 m in still air with the
# aerodynamics on, so the rotors feel ground effect (Cheeseman-Bennett,
# T/T_inf = 1/(1 - (R/4z)^2), R = 0.12 m: +33 % at the floor (clamped at z = R/2), +2.3 % at
# 0.2 m, +0.4 % at 0.5 m). The controller does not know it: the extra thrust pushes the
# vehicle up faster near the floor. Compare with --set air=null... (see apps/scenarios/README.md).
description: "Take-off to 1 m from the floor with ground effect"
controller: bsmc
trajectory: {type: setpoint, x: 0, y: 0, z: 1, psi: 0}
actuation: ideal
duration: 8
dt: 0.001
integrator: rk4
initial: {position: [0, 0, 0], euler: [0, 0, 0]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
air: {type: none}
video: {camera: fixed}
