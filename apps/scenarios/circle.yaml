# Thesis §5.3.2: circle X = 0.5 cos(pi t/20), Y = 0.5 sin(pi t/20) + 0.5, Z = 3 at m = 1.5 kg,
# 50 s, under docs/reproduction.md (ideal, psi0 = 0.5 rad, sign attitude, sat(delta/0.1) x/y/z, RK4 1e-3 s).
description: "Thesis 5.3.2: circle of radius 0.5 m at 3 m height, 40 s period"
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
video: {camera: chase}
