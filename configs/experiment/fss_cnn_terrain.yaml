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
  # theta1, V3 and the deformed variants were chosen on dev held-out sets only (seeds 777 and 888, never
  # eval.seed_base): docs/fss_cnn.md says how
  theta1: 0.3
  vigilance: [0.6, 0.4, 0.98]
  # the training phase also teaches the top stage the presented pattern's +-1 px shifts and 0.93 / 1.07
  # scalings (inside the generator's deformation model: shift +-1, scale 0.92-1.08)
  augment_shift: 1
  augment_scales: [0.93, 1.07]
eval:
  checkpoint_kind: fss_cnn
  seed_base: 1000000
  paper: {acc_after_20: 0.95, acc_after_30: 0.99}  # Hwang and Hwang, abstract and Section IV: > 95 % after 20, > 99 % after 30 patterns
  targets:  # the best held-out accuracy at a budget of at most 30 presented patterns
    - {name: terrain_ge_0.99_within_30, metric: best_within_30.terrain, op: ">=", value: 0.99}
    - {name: terrain_ge_0.95_after_20, metric: terrain.acc_at_20, op: ">=", value: 0.95}
    - {name: terrain_active_ge_0.99_within_30, metric: best_within_30.terrain_active, op: ">=", value: 0.99, required: false}
