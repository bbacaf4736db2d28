# The thesis circle in bldc mode (docs/actuation.md): the rotors follow the BLDC motor ODE (3.42) with
# speed and voltage limits, driven by the motor speed loop, and the thesis's Table 5-2 gains
# (tuned for ideal actuation). What happens is a result: see metrics.json status and the
# README's bldc note; the thesis never flew its gains through its motor model.
description: "Thesis circle, bldc actuation, thesis gains"
controller: bsmc
trajectory: {type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}
actuation: bldc
duration: 50
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
video: {camera: chase}
