# @package _global_
# The social robot as one system (Wu et al. 2019, Section III): the homeostatic Dueling DQN trained in
# irobotics/SocialRobot-v0, where asking runs the VQG on the scene and chatting runs the chit-chat whose
# reply the style-transfer model rewrites in the mood's style. Training uses the cached model outputs of the
# training scenes and the dev utterances; evaluation caches the held-out scenes (from eval.seed / seed_base)
# and the test utterances with the same frozen models, and compares with greedy, random and the
# Homeostatic-v0 policy transferred as is.
defaults:
  - override /env: social_robot
  - override /agent: social_ddqn

experiment: social_robot_ddqn
task: social
num_threads: 1
agent:
  total_frames: 300000
  learning_starts: 5000
  eps_start: 0.3  # the network starts from the Homeostatic-v0 policy (agent.init_from)
  eps_fraction: 0.3
  checkpoint_every: 25000
  dev_every: 25000
  dev_episodes: 16
eval:
  checkpoint_kind: social_robot_ddqn
  paper: {rsr: 0.9994}  # Wu et al. Table III (the homeostatic robot; the paper reports no figures of the composed system)
  episodes: 100
  seed_base: 1000000
  baselines: [greedy, random, transferred]
  baseline_checkpoints:
    transferred: checkpoints/homeostatic_ddqn
  targets:
    - {name: ddqn_rsr_ge_0.999, metric: rsr.ddqn, op: ">=", value: 0.999}
    - {name: ddqn_reward_gt_greedy, metric: reward.ddqn, op: ">", ref: reward.greedy}
    - {name: ddqn_reward_gt_random, metric: reward.ddqn, op: ">", ref: reward.random}
    - {name: ddqn_reward_gt_transferred, metric: reward.ddqn, op: ">", ref: reward.transferred}
    - {name: questions_relevant_ge_0.9, metric: question_relevant_share, op: ">=", value: 0.9}
    - {name: distinct_questions_ge_8_per_100_asks, metric: distinct_questions_per_100_asks, op: ">=", value: 8}
    - {name: reply_style_accuracy_ge_0.9, metric: reply_style_accuracy, op: ">=", value: 0.9}
