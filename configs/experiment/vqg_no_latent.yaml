# @package _global_
# Ablation of vqg: no latent (a plain LSTM captioner from the image feature, maximum likelihood only,
# questions drawn by token sampling); same E_I (agent.encoder_init).
defaults:
  - override /agent: vqg
  - override /dataset: vqg_scenes

experiment: vqg_no_latent
task: vqg
num_threads: 1
agent:
  latent: false
  use_d1: false
  use_d2: false
  decode: sample
eval:
  seed_base: 1000000
