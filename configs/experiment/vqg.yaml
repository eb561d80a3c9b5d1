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
  baseline_checkpoints:
    vqg_no_d2: checkpoints/vqg_no_d2
    vqg_no_latent: checkpoints/vqg_no_latent
