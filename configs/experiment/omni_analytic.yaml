# @package _global_
# The omni robot's analytic controllers alone (Yu and Chen): the T-S fuzzy PDC designed by LMIs and the
# T-S fuzzy SMC, on the held-out conditions of omni_residual. No checkpoint: nothing is learned.
defaults:
  - override /env: omni
  - override /agent: null

experiment: omni_analytic
task: omni
num_threads: 1
env:
  residual_hold: foh
  dhat_lead: 0.6
  dhat_gains: [0.3, 0.2]
  residual_prior: 0.2
  residual_soften: 0.7
  residual_soft_boundary: 0.2
  residual_kp: 0.7
  obs_disturbance: tracked
  reward_effort: 300.0
eval:
  checkpoint_kind: null
  episodes: 20
  seed_base: 1000000
  targets:
    - {name: smc_ise_lt_pdc.regulation, metric: ise.regulation.smc, op: "<", ref: ise.regulation.pdc}
    - {name: smc_ise_lt_pdc.tracking, metric: ise.tracking.smc, op: "<", ref: ise.tracking.pdc}
