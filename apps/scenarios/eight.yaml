# Thesis §5.3.3: figure eight X = cos(t), Y = 0.5 sin(2t), Z = 2 at m = 1.5 kg, 20 s, under
# docs/reproduction.md (ideal, psi0 = 0.5 rad, sign attitude, sat(delta/0.1) x/y/z, RK4 1e-3 s).
description: "Thesis 5.3.3: infinite-eight at 2 m height"
controller: bsmc
trajectory: {type: eight, ax: 1, ay: 0.5, omega: 1, z: 2}
actuation: ideal
duration: 20
dt: 0.001
integrator: rk4
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
video: {camera: fixed}
