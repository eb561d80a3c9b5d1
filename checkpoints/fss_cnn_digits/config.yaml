classes:
- '0'
- '1'
- '2'
- '3'
- '4'
- '5'
- '6'
- '7'
- '8'
- '9'
agent:
  name: fss_cnn
  epsilon: 0.5
  vigilance:
  - 0.6
  - 0.4
  - 0.9
  maxnet_eta_scale: 0.9
  prune_eta: 0.1
  prune_min: 0.95
  seed_cell: 5
  window2: 3
  theta1: 0.7
  theta2: 0.5
  c1_weight: 1.0
  c2_weight: 0.0
  global_weight: 0.0
  max_planes1: 32
  max_planes2: 96
  plastic_patterns: 30
  center: false
seed: 1000
presented: 1000
trained: 956
stage_inputs:
- 25
- 486
- 5400
