# The thesis circle flown by the 15 kg heavy-lift quadrotor (models/heavy_lift.xml) in bldc mode:
# the motor ODE (3.42) of a 100 rpm/V motor on a 12S (44.4 V) supply (models/README.md), rotor
# speed limit 320 rad/s. The thesis's BSMC gains diverge here (0.97 s); the backstepping (BSC)
# baseline with its shipped gains (apps/gains/bsc.yaml) flies it.
description: "Heavy-lift quadrotor (15 kg): thesis circle, bldc, BSC baseline"
model: ../../models/heavy_lift.xml
controller: bsc
gains: ../gains/bsc.yaml
trajectory: {type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}
actuation: bldc
duration: 50
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
video: {camera: chase}
