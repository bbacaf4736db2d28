# The thesis circle with the sliding-mode baseline (thesis §5.5, docs/control.md), hand-set gains from
# apps/gains/smc.yaml (sign in the attitude loops: its chattering shows in controls.png).
description: "Circle with the SMC baseline"
controller: smc
gains: ../gains/smc.yaml
trajectory: {type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}
duration: 50
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
video: {camera: chase}
