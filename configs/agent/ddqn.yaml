# Dueling double DQN built from torchrl (irobotics/agents/dqn/config.py documents every field).
defaults:
  - ddqn_schema
  - _self_
