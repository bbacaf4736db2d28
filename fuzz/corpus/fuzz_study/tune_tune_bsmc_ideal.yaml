# The thesis's tuning (§4.3): BSMC, 24 gains in [0, 100], swarm 40, 100 iterations, 20 s runs,
# IAE objective (sum over x, y, z, phi, theta, psi), the (4.53) limits (always on), ideal
# actuation. The thesis does not say which flight it tuned on; we use its circle (§5.3.2).
# The Table 5-2 gains are the starting point whose objective is reported beside ours.
controller: bsmc
gains: ../gains/thesis.yaml     # switching functions and options; the reference objective
# A purely random initial swarm (init: random, as the thesis) finds no gains that fly: with
# every gain uniform in [0, 100] the position loops ask for tilts beyond 1.5 rad within 5 s, and
# in our run none of 4040 flights stayed up. So particle 0 is the start gains (Table 5-2) and
# the other 39 are random in the box, as the thesis's bounds say. (--set init=random to see.)
init: start
tune: all
bounds: [0, 100]
plant: analytic                 # fast; the result is re-flown on MuJoCo (verify)
actuation: ideal
duration: 20
objective: {index: iae, failure_penalty: 1000}
scenarios:
  - {file: ../scenarios/circle.yaml, weight: 1}
pso: {swarm: 40, iterations: 100, seed: 1}
verify: true
