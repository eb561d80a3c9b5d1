# @package _global_
# The chit-chat's response ranker (irobotics/agents/chitchat/ranker.py) on the Chit-Chat Challenge conversations,
# scored by hits@1 among 20 on the test conversations against its untrained start (MiniLM cosine) and TF-IDF.
defaults:
  - override /agent: chitchat_ranker
  - override /dataset: chitchat_corpus

experiment: chitchat_ranker
task: chitchat_ranker
eval:
  checkpoint_kind: chitchat_ranker
  seed: 1000000
  paper: {}  # the paper's chit-chat is a seq2seq model; it reports no response-selection figures
  targets:
    - {name: ranker_gt_minilm_cosine, metric: hits_at_1.ranker, op: ">", ref: hits_at_1.minilm_cosine}
    - {name: ranker_gt_tfidf, metric: hits_at_1.ranker, op: ">", ref: hits_at_1.tfidf}
