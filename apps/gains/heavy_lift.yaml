# bsmc gains tuned by `quadsim tune apps/studies/tune_bsmc_heavy_lift.yaml` (particle swarm optimisation, thesis 4.3).
# PSO: swarm 24, iterations 40, seed 1, w 0.7, c1 1.5, c2 1.5; bounds [0, 100]; plant analytic.
# Objective: weighted sum of iae over x, y, z, phi, theta, psi on:
#   heavy_lift_circle (weight 1, ideal, 20 s)
#   heavy_lift_setpoint (weight 1, ideal, 20 s)
# Start gains (apps/studies/results/bsmc_bldc.gains.yaml): J = 1948.8380104282705; these gains: J = 8.3566918762426958.
# On the MuJoCo plant: start J = 1948.8379939567035, these gains J = 8.3581411108997283.
controller: bsmc
c_phi: 4.0586554366444236
c_theta: 86.180872791911085
c_psi: 0.076953107557636763
c_x: 0.31718909435509901
c_y: 5.0794023465435885
c_z: 1.9612430490930395
k_phi: 30.280639197746478
k_theta: 71.568858656915438
k_psi: 4.6153202815295229
k_x: 7.7301363351362919
k_y: 0
k_z: 2.690762462952037
h_phi: 41.866192054334441
h_theta: 13.706328100832261
h_psi: 8.0738069135763517
h_x: 4.3999586498006078
h_y: 3.4534964773111616
h_z: 3.6515529529652913
mu_phi: 3.1255739392116197
mu_theta: 0.13588514620125886
mu_psi: 5.789559037831908
mu_x: 0.56658829794139687
mu_y: 1.123527759551282
mu_z: 2.1656919491207862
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
