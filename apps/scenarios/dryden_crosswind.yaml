# Beyond the thesis (issue 12): the thesis circle (circle.yaml) flown through moving air, a 3 m/s
# mean crosswind along +x with Dryden turbulence (MIL-HDBK-1797 low-altitude scales at 3 m for
# a 10 m/s wind at 20 ft: L_u = L_v = 22.7 m, L_w = 3 m, sigma_u = sigma_v = 1.96 m/s,
# sigma_w = 1 m/s), acting through the model's body drag and rotor H-force (and ground effect
# near the floor at the start); docs/physics.md "Moving air and aerodynamics".
description: "The thesis circle in a Dryden crosswind (3 m/s mean), with drag"
controller: bsmc
trajectory: {type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}
actuation: ideal
duration: 50
dt: 0.001
integrator: rk4
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
air: {type: dryden, mean: [3, 0, 0], altitude: 3, w20: 10}
video: {camera: chase}
