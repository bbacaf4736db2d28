# bsmc gains tuned by `quadsim tune apps/studies/tune_bsmc_bldc.yaml` (particle swarm optimisation, thesis 4.3).
# PSO: swarm 40, iterations 100, seed 1, w 0.7, c1 1.5, c2 1.5; bounds [0, 100]; plant analytic.
# Objective: weighted sum of iae over x, y, z, phi, theta, psi on:
#   circle mass=0.5 (weight 1, bldc, 20 s)
#   circle mass=1.5 (weight 1, bldc, 20 s)
#   circle mass=10 (weight 1, bldc, 20 s)
#   circle mass=18 (weight 1, bldc, 20 s)
# Start gains (apps/studies/start_bsmc_bldc.gains.yaml): J = 20.015610936128347; these gains: J = 14.733527577643862.
# On the MuJoCo plant: start J = 20.015592786653976, these gains J = 14.733469806951074.
controller: bsmc
c_phi: 20.597170278331063
c_theta: 50.50727741902832
c_psi: 15.716072992459974
c_x: 0.46365422521151956
c_y: 4.1996487152448134
c_z: 1.601899647280131
k_phi: 17.330101061738656
k_theta: 11.586473992256167
k_psi: 13.975569961108423
k_x: 4.27397856302726
k_y: 0.21052362705524008
k_z: 2.4352324586542431
h_phi: 31.251918470492839
h_theta: 19.053564625775234
h_psi: 11.277738816521932
h_x: 7.3916124966001284
h_y: 4.3042029062114811
h_z: 3.9028476171018163
mu_phi: 0.5165224747094137
mu_theta: 0.0022795620022062722
mu_psi: 0.14457269873599585
mu_x: 0.28422026393446553
mu_y: 0.42289762472118719
mu_z: 0.31091778224153921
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
