# A larger grid to show every axis: 3 masses x 2 winds x 3 controllers x 2 actuation modes
# x 2 seeds of Dryden turbulence = 72 flights of 20 s. Figures overlay the controllers, one set
# per combination of the other axes (at most 24 sets).
base: ../scenarios/circle.yaml
set: {duration: 20}
plant: mujoco
grid:
  mass: [1.5, 5, 10]
  wind:
    - none
    - {label: gauss_markov, type: gauss_markov, sigma: [0.5, 0.5, 0.5], tau: 2}
  controller:
    - bsmc
    - {controller: smc, gains: ../gains/smc.yaml}
    - bsc
  actuation: [ideal, bldc]
  seed: [1, 2]
figures: {overlay: controller, max_groups: 24}
