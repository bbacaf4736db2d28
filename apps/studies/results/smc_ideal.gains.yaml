# smc gains tuned by `quadsim tune apps/studies/tune_smc_ideal.yaml` (particle swarm optimisation, thesis 4.3).
# PSO: swarm 40, iterations 100, seed 1, w 0.7, c1 1.5, c2 1.5; bounds [0, 100]; plant analytic.
# Objective: weighted sum of iae over x, y, z, phi, theta, psi on:
#   circle (weight 1, ideal, 20 s)
# Start gains (apps/gains/smc.yaml): J = 4.9368518322262176; these gains: J = 2.0323061543936856.
# On the MuJoCo plant: start J = 4.9368462247987255, these gains J = 2.0381648015195561.
controller: smc
lambda_phi: 27.45599763311214
lambda_theta: 43.766991398970582
lambda_psi: 17.845208240798417
lambda_x: 6.2911884594220648
lambda_y: 1.1437701536090981
lambda_z: 3.4139494741551264
k_phi: 27.163203194326837
k_theta: 89.088324261305132
k_psi: 52.24975057736836
k_x: 4.0433426099004608
k_y: 2.371664364003979
k_z: 34.353452658912616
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
