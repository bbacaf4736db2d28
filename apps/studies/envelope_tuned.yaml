# The load envelope of envelope.yaml with the PSO-tuned gains of results/ (quadsim tune with
# tune_{bsmc,smc,bsc}_ideal.yaml and tune_bsmc_bldc.yaml), so that the laws are compared with
# gains tuned the same way, in both actuation modes.
base: ../scenarios/circle.yaml
set: {duration: 50}
plant: mujoco
grid:
  wind: [none, thesis3]
  controller:
    - {controller: bsmc, gains: results/bsmc_ideal.gains.yaml, label: bsmc-pso-ideal}
    - {controller: bsmc, gains: results/bsmc_bldc.gains.yaml, label: bsmc-pso-bldc}
    - {controller: smc, gains: results/smc_ideal.gains.yaml, label: smc-pso}
    - {controller: bsc, gains: results/bsc_ideal.gains.yaml, label: bsc-pso}
  actuation: [ideal, bldc]
# min 1.5 kg, the mass the ideal-mode gains were tuned at: they diverge at 0.5 kg (see
# results/envelope_tuned_min0.5.md), which would end the bisection at its first probe.
envelope: {min: 1.5, max: 20, resolution: 0.1, final_error: 0.5}
