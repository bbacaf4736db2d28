# bsmc gains tuned by `quadsim tune apps/studies/tune_bsmc_bldc.yaml` (particle swarm optimisation, thesis 4.3).
# PSO: swarm 40, iterations 100, seed 1, w 0.7, c1 1.5, c2 1.5; bounds [0, 100]; plant analytic.
# Objective: weighted sum of iae over x, y, z, phi, theta, psi on:
#   circle mass=0.5 (weight 1, bldc, 20 s)
#   circle mass=1.5 (weight 1, bldc, 20 s)
#   circle mass=10 (weight 1, bldc, 20 s)
#   circle mass=18 (weight 1, bldc, 20 s)
# Start gains (apps/studies/start_bsmc_bldc.gains.yaml): J = 20.023309696927807; these gains: J = 14.46335040659708.
# On the MuJoCo plant: start J = 20.023293673125774, these gains J = 14.463450324807372.
controller: bsmc
c_phi: 16.62304477254969
c_theta: 40.675115399279989
c_psi: 5.4772080355710262
c_x: 0.22731972669808592
c_y: 3.5551116048424767
c_z: 1.610401536957786
k_phi: 26.577150626061904
k_theta: 56.929538364082823
k_psi: 8.6827113633665967
k_x: 6.5352471941396333
k_y: 0.17789847950756379
k_z: 2.740548697308534
h_phi: 28.135257831360246
h_theta: 23.602011704839889
h_psi: 18.61502212021724
h_x: 4.5942376780329983
h_y: 3.3262102788756547
h_z: 3.6585463501929718
mu_phi: 3.1664539570083314
mu_theta: 0.11491063280053257
mu_psi: 2.8467010752280153
mu_x: 0.4200573847386303
mu_y: 0.47601087018705979
mu_z: 1.8414806934635974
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
