# @package _global_
# SB3's DQN on the same robot: the library baseline of homeostatic_ddqn's evaluation.
defaults:
  - override /env: homeostatic
  - override /agent: sb3_dqn

experiment: homeostatic_sb3_dqn
task: homeostatic
eval:
  episodes: 100
  seed_base: 1000000
  baselines: [greedy, random]
