# @package _global_
# The social robot's chit-chat (Wu et al. 2019, III-C): seq2seq LSTM with attention trained with
# cross-entropy on chatterbot-corpus, scored on the test pairs against a TF-IDF retrieval baseline.
defaults:
  - override /agent: chitchat
  - override /dataset: dialogue

experiment: chitchat
task: chitchat
num_threads: 1
eval:
  checkpoint_kind: chitchat
  paper: {}  # the paper reports no chit-chat figures
  targets:
    - {name: seq2seq_well_formed_ge_0.9, metric: well_formed_share.seq2seq, op: ">=", value: 0.9}
    - {name: seq2seq_bleu_gt_retrieval, metric: bleu.seq2seq, op: ">", ref: bleu.retrieval, required: false}
    - {name: seq2seq_accept_gt_retrieval, metric: accept_share.seq2seq, op: ">", ref: accept_share.retrieval, required: false}
