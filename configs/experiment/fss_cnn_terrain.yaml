# @package _global_
# FSS-CNN terrain detection (Simulation 1 + learning curve on 2,000 held-out randomized laser patterns,
# generated from eval.seed_base).
defaults:
  - override /agent: fss_cnn
  - override /dataset: terrain

experiment: fss_cnn_terrain
task: fss_cnn
agent:
  center: true
  theta1: 0.5
eval:
  seed_base: 1000000
