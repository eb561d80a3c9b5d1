experiment: homeostatic_sb3_dqn
seed: 0
env:
  name: homeostatic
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
agent:
  name: sb3_dqn
  total_timesteps: 200000
  lr: 0.0003
  buffer_size: 100000
  learning_starts: 5000
  batch_size: 64
  gamma: 0.99
  train_freq: 4
  gradient_steps: 1
  target_update_interval: 2000
  exploration_fraction: 0.3
  exploration_final_eps: 0.02
  net_arch:
  - 128
  - 128
