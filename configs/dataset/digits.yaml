# @package data
# Simulation 2: vendored MNIST (data/mnist/), 19x19 binary. Score other IDX files with
# data.test_images=PATH data.test_labels=PATH. Fields: irobotics/datasets/config.py (DigitsDataConfig)
defaults:
  - digits_schema
  - _self_
