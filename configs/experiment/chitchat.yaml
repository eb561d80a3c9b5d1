# @package _global_
# The social robot's talk (Wu et al. 2019, III-C). train: the paper's seq2seq LSTM with attention on the Chit-Chat
# Challenge conversations. eval: what the person hears (memory, persona, the trained ranker, the mood's style by
# edits) against the seq2seq model and the retrieval baseline on prompts written for the evaluation, by blind
# ratings (SSA), hits@1, distinct-n and an independent on-topic check; memory, style and emotion figures beside.
defaults:
  - override /agent: chitchat
  - override /dataset: chitchat_corpus

experiment: chitchat
task: chitchat
num_threads: 2
data:
  max_tokens: 20  # prompt and reply tokens of the seq2seq model (90 % of the corpus's turns are shorter)
  min_count: 5
agent:
  steps: 3000  # the best dev BLEU came at step 2,000 (dev every 1,000): 0.35, 0.78, 0.48
  batch_size: 64
  dev_every: 1000
  save_every: 1000
  log_every: 100
eval:
  checkpoint_kind: chitchat
  seed: 1000000
  baseline_checkpoints: {chitchat_ranker: checkpoints/chitchat_ranker, person_emotion: checkpoints/person_emotion}
  paper: {}  # the paper reports no chit-chat figures
  # Published SSA for comparison (Adiwardana et al. 2020): humans 0.86, Meena 0.79, Mitsuku 0.56, Cleverbot 0.56,
  # DialoGPT 0.48, XiaoIce 0.31.
  targets:
    - {name: heard_ssa_ge_0.60, metric: ssa.served, op: ">=", value: 0.60}
    - {name: heard_sensible_ge_0.75, metric: sensible.served, op: ">=", value: 0.75}
    - {name: heard_ssa_gt_retrieval, metric: ssa.served, op: ">", ref: ssa.retrieval}
    - {name: heard_ssa_gt_seq2seq, metric: ssa.served, op: ">", ref: ssa.seq2seq}
    - {name: every_reply_rated, metric: coverage.served, op: ">=", value: 1.0}
    - {name: memory_recalled_ge_0.95, metric: memory.recalled, op: ">=", value: 0.95}
    - {name: style_read_as_intended_ge_0.85, metric: style.raters_read_intended, op: ">=", value: 0.85}
    - {name: style_self_bleu_ge_50, metric: style.self_bleu, op: ">=", value: 50}
    - {name: heard_sensible_ge_0.9_raw, metric: style.heard_sensible_over_raw, op: ">=", value: 0.9}
    - {name: no_sense_flips, metric: style.sense_flips, op: "<=", value: 0}
