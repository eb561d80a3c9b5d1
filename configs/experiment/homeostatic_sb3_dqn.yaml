# @package _global_
# SB3's DQN on the same robot: the library baseline of homeostatic_ddqn's evaluation.
defaults:
  - override /env: homeostatic
  - override /agent: sb3_dqn

experiment: homeostatic_sb3_dqn
task: homeostatic
eval:
  checkpoint_kind: homeostatic_sb3_dqn
  paper: {rsr: 0.9994, rsr_lin: 0.90, rsr_yang: 0.98, test_reward: 770.19, train_reward: 650}  # Wu et al. Table III (RSR), Section IV-A (rewards)
  targets:
    - {name: sb3_dqn_rsr_ge_0.9995, metric: rsr.sb3_dqn, op: ">=", value: 0.9995}
    - {name: sb3_dqn_rsr_gt_greedy, metric: rsr.sb3_dqn, op: ">", ref: rsr.greedy, required: false}
    - {name: random_rsr_lt_0.9, metric: rsr.random, op: "<", value: 0.9, required: false}
  episodes: 100
  seed_base: 1000000
  baselines: [greedy, random]
