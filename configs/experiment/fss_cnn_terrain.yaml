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
  # chosen on dev held-out sets only (seeds 777 and 888, training seeds 100-104 and 200-207; never eval.seed_base):
  # accuracy after 30 patterns 0.962-0.965 (seed 777, V3 0.95-0.98) and 0.960 (seed 888, V3 0.97), against
  # 0.953 and 0.936 with theta1 0.5 / V3 0.9 (docs/fss_cnn.md)
  theta1: 0.3
  # V3 chosen with the deformed variants below (dev seed 777, training seeds 100-104 and 200-204, after 30):
  # V3 0.95 / 0.97 / 0.98 / 0.99: random 0.968 / 0.976 / 0.979 / 0.977, active 0.988 / 0.990 / 0.992 / 0.992;
  # dev seed 888, active: 0.986 (V3 0.97), 0.989 (V3 0.98)
  vigilance: [0.6, 0.4, 0.98]
  # the training phase also teaches the top stage the presented pattern's +-1 px shifts and 0.93 / 1.07
  # scalings (inside the generator's deformation model: shift +-1, scale 0.92-1.08), chosen a priori;
  # dev check (V3 0.97; seeds 777 / 888, training seeds 100-104) after 30, without / with the variants:
  # 0.963 / 0.974 (seed 777), 0.960 / 0.972 (seed 888)
  augment_shift: 1
  augment_scales: [0.93, 1.07]
eval:
  seed_base: 1000000
