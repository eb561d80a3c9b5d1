# Homeostatic social robot (Wu et al. 2019). Every field and its meaning: irobotics/envs/homeostatic/config.py
defaults:
  - homeostatic_schema
  - _self_
