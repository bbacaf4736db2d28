# BSMC start gains for bldc tuning: the BSMC law set to mimic the hand-set BSC baseline
# (apps/gains/bsc.yaml) plus a small switching term. With mu = 0 the BSMC channel law is
# a = r_ddot - (k + c + h) e_dot - h (k + c) e, the BSC's is a = r_ddot - (c1 + c2) e_dot -
# (1 + c1 c2) e; so k + c + h and h (k + c) are matched (approximately for z), and mu is small.
# The thesis gains diverge in bldc within 0.1 s; these fly, and PSO refines them.
controller: bsmc
c_phi: 10
c_theta: 10
c_psi: 5
c_x: 0.75
c_y: 0.75
c_z: 1
k_phi: 10
k_theta: 10
k_psi: 5
k_x: 0.75
k_y: 0.75
k_z: 1
h_phi: 20
h_theta: 20
h_psi: 10
h_x: 2
h_y: 2
h_z: 3
mu_phi: 1
mu_theta: 1
mu_psi: 1
mu_x: 0.1
mu_y: 0.1
mu_z: 0.1
switch_x: sat
switch_y: sat
switch_z: sat
switch_phi: sign
switch_theta: sign
switch_psi: sign
boundary_x: 0.1
boundary_y: 0.1
boundary_z: 0.1
differentiator: backward
psi_source: reference
negative_thrust: divide
