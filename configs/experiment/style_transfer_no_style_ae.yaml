# @package _global_
# Table IV ablation: the paper's model without the style auto-encoder ("Ours (W/O style auto-encoder)").
defaults:
  - /experiment/style_transfer_paper
  - _self_

experiment: style_transfer_no_style_ae
agent:
  style_autoencoder: false
eval:
  targets:
    - {name: style_transfer_no_style_ae_ge_500_sentences_per_s, metric: models.style_transfer_no_style_ae.sentences_per_s, op: ">=", value: 500, required: false}
