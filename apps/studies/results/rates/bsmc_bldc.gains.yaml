# bsmc gains tuned by `quadsim tune apps/studies/rates/tune_bsmc_bldc.yaml` (particle swarm optimisation, thesis 4.3).
# PSO: swarm 24, iterations 40, seed 1, w 0.7, c1 1.5, c2 1.5; bounds [0, 100]; plant analytic.
# Objective: weighted sum of iae over x, y, z, phi, theta, psi on:
#   circle control_rate=250 (weight 1, bldc, 20 s)
# Start gains (apps/studies/start_bsmc_bldc.gains.yaml): J = 3.7839372154630992; these gains: J = 1.904406640678187.
# On the MuJoCo plant: start J = 3.7839371060679379, these gains J = 1.9044063154947988.
controller: bsmc
c_phi: 6.0836222964076079
c_theta: 14.184629504943615
c_psi: 3.7497642710210624
c_x: 2.6413172114241048
c_y: 2.760767009349542
c_z: 2.6586440005374441
k_phi: 9.5946449916500711
k_theta: 3.1837527179925571
k_psi: 20.30901255025999
k_x: 5.0938239251280839
k_y: 1.9206119854007442
k_z: 1.6025997371231906
h_phi: 40.526405447848077
h_theta: 17.809070134057141
h_psi: 31.505620208741377
h_x: 9.8376868448203822
h_y: 4.9160299764798543
h_z: 4.4809559839151136
mu_phi: 0.013844922352237618
mu_theta: 0.0012483339417442628
mu_psi: 0.46223030629773987
mu_x: 0.079439181674484813
mu_y: 0.62841637961713837
mu_z: 0.41885163281625781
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
