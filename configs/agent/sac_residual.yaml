# SB3 SAC residual on top of the omni robot's fuzzy SMC (fields: irobotics/agents/residual/config.py)
defaults:
  - sac_residual_schema
  - _self_
