# @package _global_
# Ablation of vqg_easyvqa: no D2 (no image-question relatedness discriminator); same E_I (agent.encoder_init=checkpoints/vqg_easyvqa agent.pretrain_epochs=0).
defaults:
  - /experiment/vqg_easyvqa
  - _self_

experiment: vqg_easyvqa_no_d2
agent:
  use_d2: false
