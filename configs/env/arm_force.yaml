# RA605 force scenario (Tsai et al. 2019). Every field and its meaning: irobotics/envs/arm/config.py
defaults:
  - arm_force_schema
  - _self_
