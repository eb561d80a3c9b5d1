# @package _global_
# Omni robot on the unmodelled-effects family (env.family=unmodelled: actuator delay 10-30 ms, wheel slip, payload
# shift, viscous + Coulomb friction on top of the nominal mismatch and disturbance; irobotics/robots/omni/effects.py):
# the SAC residual trained and scored on it, against the analytic priors alone (smc_prior). Held-out conditions:
# eval.seed_base + i, i < eval.episodes; tuning on the dev seeds 500,000-500,019 only (docs/omni.md).
defaults:
  - override /env: omni
  - override /agent: sac_residual

experiment: omni_residual_unmodelled
task: omni
num_threads: 1  # SAC's small networks: one torch thread on the shared machine
env:
  family: unmodelled
  # the analytic priors and observation of omni_residual (docs/omni.md), unchanged: smc_prior is the same controller
  residual_hold: foh
  dhat_lead: 0.6
  dhat_gains: [0.3, 0.2]
  residual_prior: 0.2
  residual_soften: 0.7
  residual_soft_boundary: 0.2
  residual_kp: 0.7
  obs_disturbance: tracked
  # chosen on the dev seeds 500,000-500,019 among five SAC runs (docs/omni.md): effort weight 30 (omni_residual: 300)
  # and a 0.1 s low-pass on the learned correction (against none, 0.15 s, 0.2 s, and none with a TV weight of 5)
  reward_effort: 30.0
  residual_filter: 0.1
agent:
  train_rl_only: false  # the learned part is measured against smc_prior; the RL policy alone is omni_residual's
  # the residual is an ensemble of two SAC members whose actions are averaged, chosen on the dev seeds 500,000-500,199
  # (docs/omni.md): one trained 160,000 transitions on the absolute reward (it errs on the conditions the priors
  # already handle well), one 480,000 transitions on the reward relative to the priors alone (env.reward_relative 0.4:
  # each condition weighs by its ISE ratio to smc_prior; it errs on a few large persistent disturbances)
  ensemble_reward_relative: [0.0, 0.4]
  ensemble_timesteps: [160000, 480000]
  time_limit_min: 45.0  # per member, a cap only (the 480,000-transition member took 26 min with other jobs running)
eval:
  checkpoint_kind: omni_residual
  episodes: 20
  seed_base: 1000000
  targets:
    - {name: learned_ise_15pct_below_prior.regulation, metric: ise_reduction_vs_prior.regulation, op: ">=", value: 0.15}
    - {name: learned_no_condition_5pct_worse_than_prior.regulation, metric: worst_condition_ratio_vs_prior.regulation, op: "<=", value: 1.05}
    - {name: learned_chattering_le_prior.regulation, metric: chattering.regulation.smc_residual, op: "<=", ref: chattering.regulation.smc_prior}
    - {name: learned_ise_15pct_below_prior.tracking, metric: ise_reduction_vs_prior.tracking, op: ">=", value: 0.15}
    - {name: learned_no_condition_5pct_worse_than_prior.tracking, metric: worst_condition_ratio_vs_prior.tracking, op: "<=", value: 1.05}
    - {name: learned_chattering_le_prior.tracking, metric: chattering.tracking.smc_residual, op: "<=", ref: chattering.tracking.smc_prior}
