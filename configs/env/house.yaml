# The MuJoCo house, its robot and sensors, the scripted tour, HouseExplore-v0 and the mapping pipeline
# (Alban, Chen, Lin 2019). Every field and its meaning: irobotics/envs/house/config.py, irobotics/mapping/config.py
defaults:
  - house_schema
  - _self_
