# BSMC tuned for the physical plant: bldc actuation (BLDC motor ODE (3.42), speed and voltage
# limits, motor speed loop; docs/actuation.md), where the thesis's Table 5-2 gains diverge within 0.1 s.
# The weighted set spans the thesis's load range: the circle (20 s) at 0.5, 1.5, 10 and 18 kg.
# Starting around the Table 5-2 gains (init_spread 3) PSO found gains that stay up on the
# analytic plant but track badly (J = 385) and diverge at 10 kg on MuJoCo; so the swarm starts
# around start_bsmc_bldc.gains.yaml, the BSMC law set to mimic the BSC baseline (J = 20.0,
# flies all four masses), log-uniform within a factor 2 of each gain.
controller: bsmc
gains: start_bsmc_bldc.gains.yaml
init: around_start
init_spread: 1
tune: all
bounds: [0, 100]
plant: analytic
actuation: bldc
duration: 20
objective: {index: iae, failure_penalty: 1000}
scenarios:
  - {file: ../scenarios/circle.yaml, weight: 1, set: {mass: 0.5}}
  - {file: ../scenarios/circle.yaml, weight: 1, set: {mass: 1.5}}
  - {file: ../scenarios/circle.yaml, weight: 1, set: {mass: 10}}
  - {file: ../scenarios/circle.yaml, weight: 1, set: {mass: 18}}
pso: {swarm: 40, iterations: 100, seed: 1}
verify: true
