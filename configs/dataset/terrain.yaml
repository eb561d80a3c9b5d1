# @package data
# Laser-line terrain patterns (irobotics/datasets/laser_patterns.py). Fields: irobotics/datasets/config.py (TerrainDataConfig)
defaults:
  - terrain_schema
  - _self_
