# Thesis §5.3.1: set point (2, 2, 4) m at m = 1.5 kg, under docs/reproduction.md (ideal actuation,
# psi0 = 0.5 rad, sign in the attitude loop, sat(delta/0.1) in x, y, z, RK4 at dt = 1e-3 s, 20 s).
description: "Thesis 5.3.1: hover at the set point (2, 2, 4) m"
controller: bsmc
trajectory: {type: setpoint, x: 2, y: 2, z: 4, psi: 0}
actuation: ideal
duration: 20
dt: 0.001
integrator: rk4
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
video: {enabled: true, width: 640, height: 480, fps: 30, camera: fixed}
