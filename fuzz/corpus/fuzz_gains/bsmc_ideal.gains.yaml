# bsmc gains tuned by `quadsim tune apps/studies/tune_bsmc_ideal.yaml` (particle swarm optimisation, thesis 4.3).
# PSO: swarm 40, iterations 100, seed 1, w 0.7, c1 1.5, c2 1.5; bounds [0, 100]; plant analytic.
# Objective: weighted sum of iae over x, y, z, phi, theta, psi on:
#   circle (weight 1, ideal, 20 s)
# Start gains (apps/gains/thesis.yaml): J = 2.5850310031641373; these gains: J = 1.2141114707363994.
# On the MuJoCo plant: start J = 2.5850176638229021, these gains J = 1.2139354848145525.
controller: bsmc
c_phi: 22.449952483295579
c_theta: 93.617650470093736
c_psi: 81.840524496995442
c_x: 0.0025940369046233871
c_y: 15.470973721462727
c_z: 0.23391453886895891
k_phi: 99.876249460958761
k_theta: 89.243584388805488
k_psi: 0.00031929789598490402
k_x: 18.391298118097051
k_y: 0.51587642136018985
k_z: 30.012275569237506
h_phi: 96.829112163905023
h_theta: 99.550631555203367
h_psi: 67.618248302022053
h_x: 20.634095109076629
h_y: 16.757466378933746
h_z: 1.6596510524276917
mu_phi: 100
mu_theta: 26.418462719739402
mu_psi: 99.999810863313726
mu_x: 0.27867243259017815
mu_y: 4.08831130258611
mu_z: 76.240663275039751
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
