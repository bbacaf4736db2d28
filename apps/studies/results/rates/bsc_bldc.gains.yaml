# bsc gains tuned by `quadsim tune apps/studies/rates/tune_bsc_bldc.yaml` (particle swarm optimisation, thesis 4.3).
# PSO: swarm 24, iterations 40, seed 1, w 0.7, c1 1.5, c2 1.5; bounds [0, 100]; plant analytic.
# Objective: weighted sum of iae over x, y, z, phi, theta, psi on:
#   circle control_rate=250 (weight 1, bldc, 20 s)
# Start gains (apps/gains/bsc.yaml): J = 3.2461058159587428; these gains: J = 1.8823119191951652.
# On the MuJoCo plant: start J = 3.2461057178554049, these gains J = 1.8823109919863388.
controller: bsc
c1_phi: 11.807017471309317
c1_theta: 30.798227327611418
c1_psi: 19.778918755382495
c1_x: 7.2826911318184155
c1_y: 4.114816788371626
c1_z: 4.1672705124084395
c2_phi: 64.90558575870007
c2_theta: 22.400459240531863
c2_psi: 34.280571238338041
c2_x: 7.0368087088564204
c2_y: 3.6576971912031562
c2_z: 4.5613896581957833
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
switch_x: sign
switch_y: sign
switch_z: sign
