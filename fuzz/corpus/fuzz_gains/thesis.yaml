# BSMC gains of the thesis, Table 5-2 (PSO-tuned, bounds [0, 100]), with the switching functions
# under which docs/reproduction.md reproduces chapter 5: sat(delta/0.1) in x, y, z and sign in phi, theta, psi.
# Flat "key: value" (controller/control/gains.h lists every key). Units: c, k, h in 1/s; mu in the unit of
# the sliding variable per second (m/s^2 for x, y, z; rad/s^2 for the angles).
controller: bsmc
c_phi: 4.6534
c_theta: 90.3252
c_psi: 46.0854
c_x: 2.5487
c_y: 1.7297
c_z: 0.6906
k_phi: 80.9636
k_theta: 87.8250
k_psi: 3.7395
k_x: 14.7240
k_y: 0.1348
k_z: 62.2074
h_phi: 52.8354
h_theta: 86.9526
h_psi: 9.6185
h_x: 2.0858
h_y: 0
h_z: 0.7383
mu_phi: 87.0379
mu_theta: 31.0951
mu_psi: 86.7513
mu_x: 0
mu_y: 3.2361
mu_z: 65.7034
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
