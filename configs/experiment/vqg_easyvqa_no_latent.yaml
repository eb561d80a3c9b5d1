# @package _global_
# Ablation of vqg_easyvqa: the plain LSTM captioner (no E_z, no z; tokens sampled); same E_I (agent.encoder_init=checkpoints/vqg_easyvqa agent.pretrain_epochs=0).
defaults:
  - /experiment/vqg_easyvqa
  - _self_

experiment: vqg_easyvqa_no_latent
agent:
  latent: false
  decode: sample
