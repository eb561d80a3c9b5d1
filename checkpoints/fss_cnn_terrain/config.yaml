classes:
- corner
- stairs
- clear
- obstacle
agent:
  name: fss_cnn
  epsilon: 0.5
  vigilance:
  - 0.6
  - 0.4
  - 0.98
  maxnet_eta_scale: 0.9
  prune_eta: 0.1
  prune_min: 0.95
  seed_cell: 5
  window2: 3
  theta1: 0.3
  theta2: 0.5
  c1_weight: 1.0
  c2_weight: 0.0
  global_weight: 0.0
  max_planes1: 32
  max_planes2: 96
  plastic_patterns: 30
  center: true
  augment_shift: 1
  augment_scales:
  - 0.93
  - 1.07
seed: 0
presented: 50
trained: 30
stage_inputs:
- 25
- 378
- 4200
