# @package _global_
# FSS-CNN on handwritten digits (Simulation 2): online learning curve, 5 presentation orders, against
# 1-NN on pixels, the Hamming/MAXNET clusterer alone and a small CNN given the same patterns.
defaults:
  - override /agent: fss_cnn
  - override /dataset: digits

experiment: fss_cnn_digits
task: fss_cnn
agent:
  center: false  # digits are already centred by mass in MNIST; measured better without re-centring
eval:
  seed_base: 1000000
