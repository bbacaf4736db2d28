# The sampled-control study redone with an estimator (README, "Does the ranking survive a digital
# flight?"; issue 22 item 5): the flights of rates.yaml (circle, 1.5 kg, 20 s, bldc; BSMC, SMC
# and BSC with their bldc-tuned gains, results/rates/*_bldc.gains.yaml, and their hand-set bldc
# baselines; the law sampled at 1000, 500, 250 and 100 Hz) on raw sensors through the error-state
# EKF instead of the measured-state preset mocap_imu: the motion-capture rig pose_imu (a
# BMI088-class IMU at 1 kHz, motion-capture pose at 100 Hz with 5 ms latency and mocap_imu's
# noise) and the GNSS rig gnss_imu (the IMU, GNSS at 10 Hz with 100 ms latency, barometer,
# magnetometer; docs/sensors.md, "Raw sensors and estimators"). Each cell is a Monte-Carlo over
# 30 sensor seeds: the rigs are seeded by the scenario's top-level seed, drawn here (the same 30
# seeds in every cell). Analytic plant: no ground contact, and on this grid it agrees with MuJoCo
# (3 seeds per cell, 144 flights, 2026-12-21): every flight ends the same way, divergence times
# within 2 ms, the IAE of the ok flights within 1e-8 except the hand-set SMC, whose sign switching
# makes single noisy flights part (up to 3 % in a cell's median); MuJoCo costs 1.7x the CPU.
#
# Two parts of the comparison cannot be grid values, so they are the same file with --set
# (scripts/reproduce.sh runs all four, results in results/rates/estimators*):
#  - the true-state row: a rig needs an estimator and the true state (sensors: perfect) needs
#    none (estimator: truth), and the grid is a product of its axes, so sensors x estimator
#    cannot hold the three rigs. With no wind the seed moves nothing on the true state, so one
#    flight per cell:
#      quadsim sweep apps/studies/rates/estimators.yaml --set 'grid.sensors=[perfect]' \
#        --set set.sensors=perfect --set set.estimator=truth --set montecarlo.samples=1
#  - the super-twisting law (apps/laws/super_twisting, its untuned defaults): the controller
#    axis takes bsmc, smc or bsc only, and the library lives in the build tree, which no shipped
#    file names (a path under set: resolves against the base scenario's folder, apps/scenarios):
#      quadsim sweep apps/studies/rates/estimators.yaml --set 'grid.controller=~' \
#        --set set.controller.plugin=$PWD/build/apps/laws/super_twisting/libquadsim_sta.so \
#        --set 'set.switching=~'
#    (and with the three true-state --set for its true-state row).
base: ../../scenarios/circle.yaml
# sensors and estimator here only so that the base is valid with a rig; the grid picks the rig
set: {actuation: bldc, duration: 20, control_rate: 250, sensors: pose_imu, estimator: ekf,
      figures: {enabled: false}}
plant: analytic
grid:
  controller:
    - {controller: bsmc, gains: ../results/rates/bsmc_bldc.gains.yaml, label: BSMC}
    - {controller: smc, gains: ../results/rates/smc_bldc.gains.yaml, label: SMC}
    - {controller: bsc, gains: ../results/rates/bsc_bldc.gains.yaml, label: BSC}
    - {controller: bsmc, gains: ../start_bsmc_bldc.gains.yaml, label: BSMC hand-set}
    - {controller: smc, gains: ../../gains/smc.yaml, label: SMC hand-set}
    - {controller: bsc, gains: ../../gains/bsc.yaml, label: BSC hand-set}
  control_rate: [1000, 500, 250, 100]
  sensors: [pose_imu, gnss_imu]
montecarlo:
  samples: 30
  seed: 1
  draw:
    seed: {integer: [0, 1000000]}   # the scenario seed: every sensor channel's noise and walk
