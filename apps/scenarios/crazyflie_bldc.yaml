# The thesis circle flown by the micro quadrotor (models/crazyflie.xml) in bldc mode: the motor
# ODE (3.42) fitted to the Crazyflie's measured motors (models/README.md), 4.2 V supply, rotor
# speed limit 2500 rad/s. The thesis gains diverge here (0.84 s); the BSMC gains tuned for bldc
# on the thesis vehicle (apps/studies/tune_bsmc_bldc.yaml) fly it.
description: "Micro quadrotor (30 g): thesis circle, bldc, BSMC gains tuned for bldc"
model: ../../models/crazyflie.xml
controller: bsmc
gains: ../studies/results/bsmc_bldc.gains.yaml
trajectory: {type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}
actuation: bldc
duration: 50
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
video: {camera: chase}
