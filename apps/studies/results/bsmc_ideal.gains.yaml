# bsmc gains tuned by `quadsim tune apps/studies/tune_bsmc_ideal.yaml` (particle swarm optimisation, thesis 4.3).
# PSO: swarm 40, iterations 100, seed 1, w 0.7, c1 1.5, c2 1.5; bounds [0, 100]; plant analytic.
# Objective: weighted sum of iae over x, y, z, phi, theta, psi on:
#   circle (weight 1, ideal, 20 s)
# Start gains (apps/gains/thesis.yaml): J = 2.5850027740414174; these gains: J = 1.2180176016426802.
# On the MuJoCo plant: start J = 2.585304275242335, these gains J = 1.2180186183253896.
controller: bsmc
c_phi: 58.699795788446721
c_theta: 57.216277709897398
c_psi: 41.518758193331358
c_x: 0.00060624228284257738
c_y: 10.874329564853284
c_z: 0.66355584688956215
k_phi: 100
k_theta: 97.843487425236304
k_psi: 1.4641465082338492
k_x: 21.006328401487632
k_y: 7.4774976025638482
k_z: 31.396618062158574
h_phi: 100
h_theta: 92.680113681936888
h_psi: 88.180210216944801
h_x: 14.350463891390346
h_y: 14.034202026925879
h_z: 1.6517630534229961
mu_phi: 22.255182404023437
mu_theta: 5.0848544192104708
mu_psi: 64.594225358604291
mu_x: 0.74004673750426853
mu_y: 0.82613313565952085
mu_z: 78.639086578184674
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
