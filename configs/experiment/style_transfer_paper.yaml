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
  # rho = 1; with the per-token mean used here that balance is about 0.1 (docs/style_transfer.md)
  adv_weight: 0.1
  dev_every: 200
  dev_sentences: 100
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
    - {name: style_transfer_paper_accuracy_ge_0.8465, metric: models.style_transfer_paper.accuracy, op: ">=", value: 0.8465}
    - {name: style_transfer_paper_ge_500_sentences_per_s, metric: models.style_transfer_paper.sentences_per_s, op: ">=", value: 500, required: false}
