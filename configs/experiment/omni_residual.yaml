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
  # session 5, chosen on the dev seeds 500,000-500,019 only (README, omni results): the residual ramps over the
  # env step; the observation carries the disturbance predicted 0.6 s ahead (alpha-beta tracker, g 0.3, h 0.2);
  # the residual is an analytic prior, -0.15 x that prediction, plus SAC's correction, whose size the reward
  # penalizes (effort weight 100): on dev, prior alone ISE -52.3 % / -35.6 %, TV -3.7 % / -1.3 %; with the
  # correction ISE -53.3 % / -39.2 %, TV -2.4 % / -0.4 % (effort 30: -57.0 % / -43.3 %, TV -0.4 % / +0.9 %)
  residual_hold: foh
  dhat_lead: 0.6
  dhat_gains: [0.3, 0.2]
  residual_prior: 0.15
  reward_effort: 100.0
eval:
  episodes: 20
  seed_base: 1000000
