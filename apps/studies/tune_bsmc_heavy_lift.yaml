# BSMC tuned for the 15 kg heavy-lift quadrotor (models/heavy_lift.xml), ideal actuation, where
# the thesis's Table 5-2 gains diverge (circle 0.64 s, set point 0.73 s). Objective: the circle
# and the set point, 20 s each. The swarm starts around the bldc-tuned gains of the thesis vehicle
# (results/bsmc_bldc.gains.yaml), which fly this vehicle's circle but not its set point.
# The result is apps/gains/heavy_lift.yaml.
controller: bsmc
gains: results/bsmc_bldc.gains.yaml
init: around_start
init_spread: 1
tune: all
bounds: [0, 100]
plant: analytic
actuation: ideal
duration: 20
objective: {index: iae, failure_penalty: 1000}
scenarios:
  - {file: ../scenarios/heavy_lift_circle.yaml, weight: 1}
  - {file: ../scenarios/heavy_lift_setpoint.yaml, weight: 1}
pso: {swarm: 24, iterations: 40, seed: 1}
verify: true
