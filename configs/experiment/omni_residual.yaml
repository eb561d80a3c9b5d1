# @package _global_
# Omni robot: T-S fuzzy PDC (LMIs), T-S fuzzy SMC, and an SB3 SAC residual on the SMC; the RL policy alone
# is trained with the same budget. Held-out conditions: eval.seed_base + i, i < eval.episodes.
defaults:
  - override /env: omni
  - override /agent: sac_residual

experiment: omni_residual
task: omni
num_threads: 1  # SAC's small networks: one torch thread is ~40x faster than two on the shared 2-core machine
env:
  # chosen on the dev seeds 500,000-500,099 only (docs/omni.md): the residual ramps over the env step (foh);
  # three analytic priors, which SAC's correction adds to: -0.2 x the disturbance predicted 0.6 s ahead
  # (alpha-beta tracker, g 0.3, h 0.2), the SMC's switching term blended (weight 0.7) towards a boundary layer of
  # 0.2, and velocity-error feedback -0.7 (y - r); the observation's disturbance [6:9] is the tracker's level; the
  # reward penalizes the size of the correction (effort weight 300). Rule: the largest share of random 20-condition
  # dev subsets on which every residual target holds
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
  checkpoint_kind: omni_residual
  episodes: 20
  seed_base: 1000000
  targets:
    - {name: smc_ise_lt_pdc.regulation, metric: ise.regulation.smc, op: "<", ref: ise.regulation.pdc}
    - {name: smc_ise_lt_pdc.tracking, metric: ise.tracking.smc, op: "<", ref: ise.tracking.pdc}
    - {name: residual_ise_reduction_ge_30pct.regulation, metric: ise_reduction.regulation.smc_residual, op: ">=", value: 0.30}
    - {name: residual_no_condition_5pct_worse.regulation, metric: worst_condition_ratio.regulation.smc_residual, op: "<=", value: 1.05}
    - {name: residual_chattering_le_smc.regulation, metric: chattering.regulation.smc_residual, op: "<=", ref: chattering.regulation.smc}
    - {name: residual_ise_reduction_ge_30pct.tracking, metric: ise_reduction.tracking.smc_residual, op: ">=", value: 0.30}
    - {name: residual_no_condition_5pct_worse.tracking, metric: worst_condition_ratio.tracking.smc_residual, op: "<=", value: 1.05}
    - {name: residual_chattering_le_smc.tracking, metric: chattering.tracking.smc_residual, op: "<=", ref: chattering.tracking.smc}
    # the learned part against the analytic priors alone (smc_prior)
    - {name: learned_ise_15pct_below_prior.regulation, metric: ise_reduction_vs_prior.regulation, op: ">=", value: 0.15}
    - {name: learned_no_condition_5pct_worse_than_prior.regulation, metric: worst_condition_ratio_vs_prior.regulation, op: "<=", value: 1.05}
    - {name: learned_chattering_le_prior.regulation, metric: chattering.regulation.smc_residual, op: "<=", ref: chattering.regulation.smc_prior}
    - {name: learned_ise_15pct_below_prior.tracking, metric: ise_reduction_vs_prior.tracking, op: ">=", value: 0.15}
    - {name: learned_no_condition_5pct_worse_than_prior.tracking, metric: worst_condition_ratio_vs_prior.tracking, op: "<=", value: 1.05}
    - {name: learned_chattering_le_prior.tracking, metric: chattering.tracking.smc_residual, op: "<=", ref: chattering.tracking.smc_prior}
