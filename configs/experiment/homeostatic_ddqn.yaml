# @package _global_
# The default experiment: Dueling double DQN for the homeostatic robot, evaluated on 100 seeded
# episodes against the greedy dominant-motivation policy, a random policy and SB3's DQN.
defaults:
  - override /env: homeostatic
  - override /agent: ddqn

experiment: homeostatic_ddqn
task: homeostatic
eval:
  checkpoint_kind: homeostatic_ddqn
  paper: {rsr: 0.9994, rsr_lin: 0.90, rsr_yang: 0.98, test_reward: 770.19, train_reward: 650}  # Wu et al. Table III (RSR), Section IV-A (rewards)
  targets:
    - {name: ddqn_rsr_ge_0.9995, metric: rsr.ddqn, op: ">=", value: 0.9995}
    - {name: ddqn_rsr_gt_greedy, metric: rsr.ddqn, op: ">", ref: rsr.greedy, required: false}
    - {name: random_rsr_lt_0.9, metric: rsr.random, op: "<", value: 0.9, required: false}
  episodes: 100
  seed_base: 1000000
  baselines: [greedy, random, sb3_dqn]
  baseline_checkpoints:
    sb3_dqn: checkpoints/homeostatic_sb3_dqn
