# bsc gains tuned by `quadsim tune apps/studies/tune_bsc_ideal.yaml` (particle swarm optimisation, thesis 4.3).
# PSO: swarm 40, iterations 100, seed 1, w 0.7, c1 1.5, c2 1.5; bounds [0, 100]; plant analytic.
# Objective: weighted sum of iae over x, y, z, phi, theta, psi on:
#   circle (weight 1, ideal, 20 s)
# Start gains (apps/gains/bsc.yaml): J = 3.249748389368103; these gains: J = 1.4436920975170113.
# On the MuJoCo plant: start J = 3.2497463605110473, these gains J = 1.4432409260012937.
controller: bsc
c1_phi: 88.906427531263802
c1_theta: 73.829113564444597
c1_psi: 85.875209045884716
c1_x: 12.301903843830823
c1_y: 12.774965312086872
c1_z: 4.9619804776310863
c2_phi: 62.242314439982962
c2_theta: 84.479963281158192
c2_psi: 93.809281260923285
c2_x: 46.818340820598607
c2_y: 13.073556676637015
c2_z: 4.4924999015869735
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
