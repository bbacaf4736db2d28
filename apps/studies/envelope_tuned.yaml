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
envelope: {min: 0.5, max: 20, resolution: 0.1, final_error: 0.5}
