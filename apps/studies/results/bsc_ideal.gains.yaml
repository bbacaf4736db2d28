# bsc gains tuned by `quadsim tune apps/studies/tune_bsc_ideal.yaml` (particle swarm optimisation, thesis 4.3).
# PSO: swarm 40, iterations 100, seed 1, w 0.7, c1 1.5, c2 1.5; bounds [0, 100]; plant analytic.
# Objective: weighted sum of iae over x, y, z, phi, theta, psi on:
#   circle (weight 1, ideal, 20 s)
# Start gains (apps/gains/bsc.yaml): J = 3.249744459203284; these gains: J = 1.4687984065390591.
# On the MuJoCo plant: start J = 3.249744398193477, these gains J = 1.4976993325400247.
controller: bsc
c1_phi: 59.651321589746665
c1_theta: 53.196704506317012
c1_psi: 82.326617212993597
c1_x: 17.253515290689919
c1_y: 14.368036081852082
c1_z: 4.0720247158566769
c2_phi: 54.071865842603742
c2_theta: 91.972450888995837
c2_psi: 55.632532975388358
c2_x: 31.520166828204122
c2_y: 11.250964912220537
c2_z: 5.5868529899901338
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
