# The KITTI drive of the gtsam wheel with degraded GPS / VO / compass (Cai, Kao, Lin and beyond).
# Every field and its meaning: irobotics/estimation/config.py (EkfKittiConfig)
defaults:
  - ekf_kitti_schema
  - _self_
