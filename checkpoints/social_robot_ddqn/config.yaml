experiment: social_robot_ddqn
seed: 0
env:
  name: social_robot
  episode_steps: 1000
  init_drive_max: 0.6
  growth:
  - 0.0096
  - 0.0064
  - 0.0088
  - 0.008
  - 0.0096
  - 0.0088
  growth_noise: 0.6
  satisfy:
  - 0.22
  - 0.2
  - 0.22
  - 0.22
  - 0.22
  - 0.22
  setup_efficacy: 0.3
  no_human_factor: 0.25
  energy_cost:
  - 0.0
  - 0.0
  - 0.02
  - 0.025
  - 0.008
  - 0.008
  - 0.0
  heat:
  - 0.0
  - 0.0
  - 0.09
  - 0.12
  - 0.0
  - 0.0
  - 0.0
  cooling: 0.02
  rest_cooling: 0.25
  overheat_threshold: 0.7
  overheat_growth: 0.03
  human_arrive: 0.02
  human_leave: 0.06
  find_success: 0.7
  encourage_prob: 0.3
  encourage_steps: 8
  encourage_growth_factor: 0.3
  stimulus_weights:
  - - 0.0
    - 0.0
    - 0.0
  - - 0.25
    - 0.0
    - 0.0
  - - 0.0
    - -0.1
    - -0.05
  - - 0.0
    - 0.05
    - -0.05
  - - 0.0
    - 0.05
    - -0.05
  - - 0.0
    - 0.05
    - -0.05
  desired_lower:
  - 0.05
  - 0.05
  - 0.05
  - 0.05
  - 0.05
  - 0.05
  desired_upper:
  - 0.6
  - 0.6
  - 0.65
  - 0.65
  - 0.65
  - 0.65
  kappa: 0.2
  lam: -0.5
  nu: 5
  user_positive:
  - 0.0
  - 0.0
  - 0.1
  - 0.4
  - 0.2
  - 0.3
  - 0.0
  user_negative:
  - 0.0
  - 0.0
  - 0.05
  - 0.1
  - 0.2
  - 0.05
  - 0.0
  mood_weights:
  - 0.25
  - 0.15
  - 0.15
  - 0.15
  - 0.15
  - 0.15
  mood_mu: 0.2
  mood_epsilon: 0.1
  mood_eta: 0.44
  emotion_change: 0.05
  scene_seed: 7000000
  n_scenes: 64
  scene_steps: 250
  question_draws: 16
  vqg_samples: 10
  utterance_split: dev
  irrelevant_negative: 0.25
  chat_positive_if_positive: 0.4
  chat_negative_if_positive: 0.05
  chat_positive_if_negative: 0.05
  chat_negative_if_negative: 0.35
  cheer_up: true
  cheer_up_prob: 0.5
  hurt_prob: 0.3
  cache: checkpoints/social_robot_ddqn/model_cache.json
  vqg_checkpoint: checkpoints/vqg
  chitchat_checkpoint: checkpoints/chitchat
  translator_checkpoint: checkpoints/style_transfer
  judge_checkpoint: checkpoints/style_evaluators/judge
agent:
  name: social_ddqn
  total_frames: 300000
  num_envs: 32
  steps_per_iter: 2
  updates_per_iter: 1
  batch_size: 1024
  buffer_size: 200000
  learning_starts: 5000
  lr: 0.0003
  gamma: 0.99
  hidden:
  - 128
  - 128
  head_hidden: 128
  eps_start: 0.3
  eps_end: 0.02
  eps_fraction: 0.3
  tau: 0.005
  loss_function: smooth_l1
  grad_clip: 10.0
  checkpoint_every: 25000
  dev_every: 25000
  dev_episodes: 16
  dev_seed: 500000
  init_from: checkpoints/homeostatic_ddqn
