# Dueling double DQN of the social robot: the homeostatic one (irobotics/agents/dqn/config.py) plus
# init_from (irobotics/agents/social/config.py), the Homeostatic-v0 policy it starts from.
defaults:
  - social_ddqn_schema
  - _self_
