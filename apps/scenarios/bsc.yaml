# The thesis circle with the backstepping baseline (thesis §5.5, docs/control.md), gains from
# apps/gains/bsc.yaml.
description: "Circle with the backstepping (BSC) baseline"
controller: bsc
gains: ../gains/bsc.yaml
trajectory: {type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}
duration: 50
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
video: {camera: chase}
