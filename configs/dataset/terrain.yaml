# @package data
# Laser-line terrain patterns (irobotics/envs/terrain/laser_patterns.py). Fields: irobotics/agents/fss_cnn/config.py
defaults:
  - terrain_schema
  - _self_
