# RA605 surface scenario (Tsai et al. 2019). Every field and its meaning: irobotics/envs/arm/config.py
defaults:
  - arm_surface_schema
  - _self_
