# @package _global_
# The paper's text style translation model (Wu et al. 2019, III-C): E_y with style auto-encoder, two-layer
# LSTM E_z started from y, one-layer LSTM G started from [z, y], N+1 TextCNN discriminator over hidden states
# (professor forcing, Gumbel-softmax), cycle-consistency loss, LM pretraining. Sized for the CPU budget.
defaults:
  - override /agent: cross_aligned
  - override /dataset: yelp

experiment: style_transfer_paper
task: style_transfer
num_threads: 1
agent:
  dim_z: 192
  dim_y: 64
  batch_size: 48
  pretrain_steps: 200
  ae_steps: 2000
  steps: 800
  dev_every: 200
  dev_sentences: 100
