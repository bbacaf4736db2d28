# The thesis circle (circle.yaml) flown on raw sensors through the error-state EKF: the
# motion-capture rig pose_imu (a BMI088-class IMU at 1 kHz, motion-capture pose at 100 Hz with
# 5 ms latency and the noise of the mocap_imu preset; docs/sensors.md, "Raw sensors and
# estimators"), estimator: ekf, and BSMC sampled at 250 Hz with the gains tuned for that rate
# in bldc actuation (apps/studies/rates/tune_bsmc_bldc.yaml, 20 s, as the sampled-control
# study flies them). timeseries.csv logs the estimate the law read (x_meas .. r_meas).
description: "Circle with BSMC at 250 Hz on IMU + motion-capture pose through the EKF"
controller: bsmc
gains: ../studies/results/rates/bsmc_bldc.gains.yaml
trajectory: {type: circle, cx: 0, cy: 0.5, radius: 0.5, period: 40, z: 3}
actuation: bldc
duration: 20
dt: 0.001
integrator: rk4
initial: {position: [0, 0, 0], euler: [0, 0, 0.5]}
switching:
  position: {function: sat, boundary: 0.1}
  attitude: sign
control_rate: 250
sensors: pose_imu
estimator: ekf
seed: 1
video: {camera: chase}
