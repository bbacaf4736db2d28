# The thesis set point (2, 2, 4) m (setpoint.yaml) flown by the Crazyflie 2.x-class micro
# quadrotor (models/crazyflie.xml, 30 g): the model's mass and inertia, the thesis's Table 5-2
# gains, ideal actuation. Only the model differs from setpoint.yaml.
description: "Micro quadrotor (30 g): thesis set point, thesis gains, ideal"
model: ../../models/crazyflie.xml
controller: bsmc
trajectory: {type: setpoint, x: 2, y: 2, z: 4, psi: 0}
actuation: ideal
duration: 20
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
video: {camera: chase}
