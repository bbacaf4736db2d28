# The load envelope (thesis §5.4 and §6.1: BSMC 18 kg, 12 kg under the largest wind; SMC 10 kg;
# BSC 13 kg): per controller, wind and actuation mode, the largest mass on a 0.1 kg grid for
# which the circle (50 s) still tracks: status ok and max |p - p_des| <= 0.5 m over the last
# 20 % of the run. Bisection: about 10 flights per row instead of 196 for a scan.
base: ../scenarios/circle.yaml
set: {duration: 50}
plant: mujoco
grid:
  wind: [none, thesis3]
  controller: [bsmc, smc, bsc]
  actuation: [ideal, bldc]
envelope: {min: 0.5, max: 20, resolution: 0.1, final_error: 0.5}
final_window: 0.2
