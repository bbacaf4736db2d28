# The thesis circle (circle.yaml) flown by the 15 kg heavy-lift quadrotor (models/heavy_lift.xml),
# ideal actuation, with BSMC gains tuned for it (apps/gains/heavy_lift.yaml, from
# apps/studies/tune_bsmc_heavy_lift.yaml): the thesis gains diverge at 0.64 s on this vehicle.
description: "Heavy-lift quadrotor (15 kg): thesis circle, tuned BSMC gains, ideal"
model: ../../models/heavy_lift.xml
controller: bsmc
gains: ../gains/heavy_lift.yaml
trajectory: {type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}
actuation: ideal
duration: 50
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
# sat(delta/0.1) in the attitude loops too: with the tuned gains' sign there the yaw torque
# chatters between its (4.53) limits at every step (rotors 1, 3 and 2, 4 switching off in turn);
# sat gives the same IAE (to 1e-3) without it.
switching:
  attitude: {function: sat, boundary: 0.1}
video: {camera: chase}
