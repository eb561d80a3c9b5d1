# RA605 teaching scenario (Tsai et al. 2019). Every field and its meaning: irobotics/envs/arm/config.py
defaults:
  - arm_teaching_schema
  - _self_
