# @package _global_
# Ablation of vqg: no D2 (no image-question relatedness discriminator); same E_I (agent.encoder_init).
defaults:
  - override /agent: vqg
  - override /dataset: vqg_scenes

experiment: vqg_no_d2
task: vqg
num_threads: 1
agent:
  use_d2: false
eval:
  seed_base: 1000000
