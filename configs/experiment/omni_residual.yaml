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
  episodes: 20
  seed_base: 1000000
