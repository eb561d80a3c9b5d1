# @package _global_
# The default experiment: Dueling double DQN for the homeostatic robot, evaluated on 100 seeded
# episodes against the greedy dominant-motivation policy, a random policy and SB3's DQN.
defaults:
  - override /env: homeostatic
  - override /agent: ddqn

experiment: homeostatic_ddqn
task: homeostatic
eval:
  episodes: 100
  seed_base: 1000000
  baselines: [greedy, random, sb3_dqn]
  baseline_checkpoints:
    sb3_dqn: checkpoints/homeostatic_sb3_dqn
