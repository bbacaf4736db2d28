# BSC tuned the same way as the thesis's BSMC (tune_bsmc_ideal.yaml): all gains in [0, 100],
# swarm 40, 100 iterations, the circle for 20 s, IAE objective, ideal actuation; particle 0 is
# the hand-set baseline (apps/gains/bsc.yaml), so the comparison with BSMC is fair.
controller: bsc
gains: ../gains/bsc.yaml
init: start
tune: all
bounds: [0, 100]
plant: analytic
actuation: ideal
duration: 20
objective: {index: iae, failure_penalty: 1000}
scenarios:
  - {file: ../scenarios/circle.yaml, weight: 1}
pso: {swarm: 40, iterations: 100, seed: 1}
verify: true
