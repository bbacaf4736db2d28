# BSC baseline (docs/control.md): classic backstepping, no switching term. e2 = e_dot + c1 e; commanded
# acceleration = ref_ddot - c1 e_dot - e - c2 e2. Hand-set (not tuned) so that it flies the thesis
# circle at 1.5 kg on the analytic plant (tests/test_controller_baselines.cc). c1, c2 in 1/s.
controller: bsc
c1_phi: 20
c1_theta: 20
c1_psi: 10
c1_x: 1.5
c1_y: 1.5
c1_z: 2
c2_phi: 20
c2_theta: 20
c2_psi: 10
c2_x: 2
c2_y: 2
c2_z: 3
differentiator: backward
psi_source: reference
