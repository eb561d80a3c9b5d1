# Omni-directional mobile robot (Yu and Chen 2019). Every field and its meaning: irobotics/envs/omni/config.py
defaults:
  - omni_schema
  - _self_
