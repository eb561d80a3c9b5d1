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
  # Shen et al. (2017) weigh a per-sentence (token-summed) reconstruction loss against the adversarial loss with
  # rho = 1; with the per-token mean used here that balance is about 0.1 (measured: with 1.0 the reconstruction
  # loss rose from 3.7 to 4.6 nats per token within 150 cross-aligned steps).
  adv_weight: 0.1
  dev_every: 200
  dev_sentences: 100
