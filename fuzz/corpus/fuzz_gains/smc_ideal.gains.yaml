# smc gains tuned by `quadsim tune apps/studies/tune_smc_ideal.yaml` (particle swarm optimisation, thesis 4.3).
# PSO: swarm 40, iterations 100, seed 1, w 0.7, c1 1.5, c2 1.5; bounds [0, 100]; plant analytic.
# Objective: weighted sum of iae over x, y, z, phi, theta, psi on:
#   circle (weight 1, ideal, 20 s)
# Start gains (apps/gains/smc.yaml): J = 4.9380383799018146; these gains: J = 2.0257802878538405.
# On the MuJoCo plant: start J = 4.9442185069375988, these gains J = 2.0300825765747845.
controller: smc
lambda_phi: 30.887523498169813
lambda_theta: 27.241651554602054
lambda_psi: 20.021033606456065
lambda_x: 1.1934814081726708
lambda_y: 1.2167374354020666
lambda_z: 3.3180435197554248
k_phi: 41.844071895265806
k_theta: 53.942939987951142
k_psi: 52.420554685108165
k_x: 3.7332408058863047
k_y: 2.3279943762767545
k_z: 36.057261738841952
boundary_phi: 0.10000000000000001
boundary_psi: 0.10000000000000001
boundary_theta: 0.10000000000000001
boundary_x: 0.10000000000000001
boundary_y: 0.10000000000000001
boundary_z: 0.10000000000000001
differentiator: backward
filter_wn: 200
filter_zeta: 1
negative_thrust: divide
psi_source: reference
switch_phi: sign
switch_psi: sign
switch_theta: sign
switch_x: sat
switch_y: sat
switch_z: sat
