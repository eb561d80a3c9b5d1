# @package _global_
# Visual question generation (Wu et al. 2019, III-D): E_I pretrained on scene attributes and frozen,
# Gumbel-softmax CVAE (E_z, G), D1 professor forcing, D2 image-question relatedness.
# The ablations' published checkpoints are scored on the same test scenes.
defaults:
  - override /agent: vqg
  - override /dataset: vqg_scenes

experiment: vqg
task: vqg
num_threads: 1
agent:
  verify: true  # perception check of the generated questions (not in the paper; irobotics/agents/vqg/verify.py)
eval:
  seed_base: 1000000
  checkpoint_kind: vqg
  paper: {dm: 0.879, ri: 0.917, rs: 0.996, distinct_per_image: 15.7}  # Wu et al. Section IV-C (human-judged, 50 images)
  targets:
    - {name: dm_ge_0.9, metric: dm, op: ">=", value: 0.90}
    - {name: ri_ge_0.95, metric: ri, op: ">=", value: 0.95}
    - {name: rs_ge_0.99, metric: rs, op: ">=", value: 0.99}
    - {name: distinct_per_image_ge_16, metric: distinct_per_image, op: ">=", value: 16.0}
    - {name: gen_le_0.5s, metric: measured.gen_seconds_per_image_median, op: "<=", value: 0.5}
  baseline_checkpoints:
    vqg_no_d2: checkpoints/vqg_no_d2
    vqg_no_latent: checkpoints/vqg_no_latent
