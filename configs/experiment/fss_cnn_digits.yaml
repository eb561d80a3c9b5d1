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
  checkpoint_kind: fss_cnn
  seed_base: 1000000
  paper: {acc_after_20: 0.95, acc_after_30: 0.99}  # Hwang and Hwang, abstract and Section IV: > 95 % after 20, > 99 % after 30 patterns
  targets:
    - {name: fss_cnn_above_every_baseline_at_every_budget, metric: min_margin_over_best_baseline, op: ">", value: 0.0}
    - {name: paper_gt_0.95_after_20, metric: digits.fss_cnn.acc_at_20, op: ">", value: 0.95, required: false}
    - {name: paper_gt_0.99_after_30, metric: digits.fss_cnn.acc_at_30, op: ">", value: 0.99, required: false}
