# The thesis circle in bldc mode on a small battery (docs/actuation.md, "Battery"): a 6S LiPo
# pack (the shipped Chen & Rincon-Mora cell curve) of 0.05 Ah with 50 mOhm, full at the start.
# The motors' voltage limit is the pack's terminal voltage: 23.5 V at the take-off burst (23 A),
# 24.2 V on the circle at 1 s (3 A), sinking with the charge (23.1 V at 10 s, 21.7 V at 30 s)
# until it crosses 6 x 3.3 V = 19.8 V at 31.90 s (SoC 0.032) and the flight ends
# battery_depleted. The thesis gains diverge in bldc mode; the BSMC gains tuned for bldc
# (apps/studies/tune_bsmc_bldc.yaml) fly it.
description: "Thesis circle, bldc, on a small 6S LiPo until it is depleted"
controller: bsmc
gains: ../studies/results/bsmc_bldc.gains.yaml
trajectory: {type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}
actuation: bldc
battery: {cells: 6, capacity: 0.05, r_internal: 0.05, soc0: 1, ocv: lipo, cutoff: 3.3}
duration: 50
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
video: {camera: chase}
