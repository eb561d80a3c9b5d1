# stable-baselines3 DQN baseline.
defaults:
  - sb3_dqn_schema
  - _self_
