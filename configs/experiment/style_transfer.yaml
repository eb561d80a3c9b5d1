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
  checkpoint_kind: style_transfer
  # Wu et al. Section IV-B: the judge's accuracy (%) and Table IV (transfer accuracy, %)
  paper:
    judge_accuracy: 97.47
    table_iv:
      "Hu et al. (2017)": 83.5
      "Shen et al. (2017): cross-aligned auto-encoder": 78.4
      "Shen et al. (2018 github code)": 83.94
      "Ours (W/O style auto-encoder)": 82.05
      "Ours (W/ style auto-encoder)": 84.65
  targets:
    - {name: style_transfer_paper_accuracy_ge_0.8465, metric: models.style_transfer_paper.accuracy, op: ">=", value: 0.8465, required: false}
    - {name: style_transfer_accuracy_ge_0.88, metric: models.style_transfer.accuracy, op: ">=", value: 0.88}
    - {name: style_transfer_self_bleu_ge_55.0, metric: models.style_transfer.self_bleu, op: ">=", value: 55.0}
    - {name: style_transfer_ge_500_sentences_per_s, metric: models.style_transfer.sentences_per_s, op: ">=", value: 500, required: false}
    - {name: style_transfer_paper_ge_500_sentences_per_s, metric: models.style_transfer_paper.sentences_per_s, op: ">=", value: 500, required: false}
    - {name: style_transfer_no_style_ae_ge_500_sentences_per_s, metric: models.style_transfer_no_style_ae.sentences_per_s, op: ">=", value: 500, required: false}
    - {name: style_transfer_shen_ge_500_sentences_per_s, metric: models.style_transfer_shen.sentences_per_s, op: ">=", value: 500, required: false}
  baseline_checkpoints:
    style_transfer_paper: checkpoints/style_transfer_paper
    style_transfer_no_style_ae: checkpoints/style_transfer_no_style_ae
    style_transfer_shen: checkpoints/style_transfer_shen
