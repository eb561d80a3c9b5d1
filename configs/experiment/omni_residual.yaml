# @package _global_
# Omni robot: T-S fuzzy PDC (LMIs), T-S fuzzy SMC, and an SB3 SAC residual on the SMC; the RL policy alone
# is trained with the same budget. Held-out conditions: eval.seed_base + i, i < eval.episodes.
defaults:
  - override /env: omni
  - override /agent: sac_residual

experiment: omni_residual
task: omni
num_threads: 1  # SAC's small networks: one torch thread is ~40x faster than two on the shared 2-core machine
eval:
  episodes: 20
  seed_base: 1000000
