# smc gains tuned by `quadsim tune apps/studies/rates/tune_smc_bldc.yaml` (particle swarm optimisation, thesis 4.3).
# PSO: swarm 24, iterations 40, seed 1, w 0.7, c1 1.5, c2 1.5; bounds [0, 100]; plant analytic.
# Objective: weighted sum of iae over x, y, z, phi, theta, psi on:
#   circle control_rate=250 (weight 1, bldc, 20 s)
# Start gains (apps/gains/smc.yaml): J = 5.1879416983690998; these gains: J = 4.4717372809079139.
# On the MuJoCo plant: start J = 5.1829978282880385, these gains J = 4.4732319197929238.
controller: smc
lambda_phi: 12.242754683751722
lambda_theta: 14.97085206852325
lambda_psi: 14.12134975807925
lambda_x: 1.5959245352161886
lambda_y: 2.8376597773300318
lambda_z: 1.8354245316305575
k_phi: 84.690710467483953
k_theta: 17.901383812708467
k_psi: 26.57778591857117
k_x: 1.9311611580620467
k_y: 1.2313325031591666
k_z: 5.8416279020497424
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
