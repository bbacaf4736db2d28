# The figure eight (5.3.3) flown by the X-configuration airframe (models/quadrotor_x.xml): rotors
# at 45 degrees to the body axes. The allocation is built from the rotor sites, so the same gains
# fly it; compare with eight.yaml.
description: "Figure eight on the X airframe"
model: ../../models/quadrotor_x.xml
controller: bsmc
trajectory: {type: eight, ax: 1, ay: 0.5, omega: 1, z: 2}
duration: 20
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
video: {camera: fixed}
