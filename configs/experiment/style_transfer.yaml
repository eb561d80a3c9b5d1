# @package _global_
# The stronger model: mask-and-infill (Li et al. 2018 salience markers + a style-conditioned masked LM),
# trained from scratch on the Yelp training split. Eval also scores the paper's model and its ablations
# (eval.baseline_checkpoints) so that the report puts every variant next to the paper's Table IV.
defaults:
  - override /agent: mask_infill
  - override /dataset: yelp

experiment: style_transfer
task: style_transfer
num_threads: 1
eval:
  baseline_checkpoints:
    style_transfer_paper: checkpoints/style_transfer_paper
    style_transfer_no_style_ae: checkpoints/style_transfer_no_style_ae
    style_transfer_shen: checkpoints/style_transfer_shen
