# @package _global_
# Table IV ablation: Shen et al. (2017)'s cross-aligned auto-encoder: two binary discriminators, no style
# auto-encoder, no cycle loss, no LM pretraining; otherwise the budget of style_transfer_paper.
defaults:
  - /experiment/style_transfer_paper
  - _self_

experiment: style_transfer_shen
agent:
  discriminator: two
  style_autoencoder: false
  cycle_weight: 0.0
  pretrain_steps: 0
eval:
  targets:
    - {name: style_transfer_shen_ge_500_sentences_per_s, metric: models.style_transfer_shen.sentences_per_s, op: ">=", value: 500, required: false}
