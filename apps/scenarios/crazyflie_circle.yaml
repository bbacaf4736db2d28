# The thesis circle (circle.yaml) flown by the Crazyflie 2.x-class micro quadrotor
# (models/crazyflie.xml, 30 g) with the thesis's Table 5-2 gains, ideal actuation.
description: "Micro quadrotor (30 g): thesis circle, thesis gains, ideal"
model: ../../models/crazyflie.xml
controller: bsmc
trajectory: {type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}
actuation: ideal
duration: 50
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
video: {camera: chase}
