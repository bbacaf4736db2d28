# Thesis §5.3.4: helix X = cos(0.05t) - cos^3(0.05t), Y = sin(0.05t) - sin^3(0.05t), Z = 0.3 t at
# m = 1.5 kg, 20 s, under docs/reproduction.md (ideal, psi0 = 0.5 rad, sign attitude, sat(delta/0.1) x/y/z).
description: "Thesis 5.3.4: complex helix climbing at 0.3 m/s"
controller: bsmc
trajectory: {type: helix, scale: 1, omega: 0.05, climb: 0.3, z0: 0}
actuation: ideal
duration: 20
dt: 0.001
integrator: rk4
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
video: {camera: chase}
