# SMC baseline (docs/control.md): s = e_dot + lambda e; commanded acceleration = ref_ddot - lambda e_dot
# - k sw(s). Hand-set (not tuned) so that it flies the thesis circle at 1.5 kg on the analytic
# plant (tests/test_controller_baselines.cc). lambda in 1/s; k in m/s^2 (x, y, z) or rad/s^2.
# A pure sign in the position loops runs away in a fixed-step simulation (docs/control.md), so x, y, z use
# a thin boundary layer; the attitude loops keep sign and chatter, as the thesis reports.
controller: smc
lambda_phi: 20
lambda_theta: 20
lambda_psi: 10
lambda_x: 1.5
lambda_y: 1.5
lambda_z: 2
k_phi: 40
k_theta: 40
k_psi: 20
k_x: 1.5
k_y: 1.5
k_z: 4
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
