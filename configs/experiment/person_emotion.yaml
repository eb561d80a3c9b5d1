# @package _global_
# The person's emotion for eq. 4 (irobotics/agents/chitchat/emotion.py), trained on annotated Chit-Chat Challenge
# utterances (data/emotion/), scored on the held-out annotated and written utterances against VADER.
defaults:
  - override /agent: person_emotion
  - override /dataset: chitchat_corpus

experiment: person_emotion
task: person_emotion
eval:
  checkpoint_kind: person_emotion
  paper: {}  # the paper reads the user's emotion but reports no accuracy
  targets:
    - {name: reader_ge_0.85_on_held_out, metric: accuracy.reader.all, op: ">=", value: 0.85}
    - {name: reader_gt_vader, metric: accuracy.reader.all, op: ">", ref: accuracy.vader.all}
