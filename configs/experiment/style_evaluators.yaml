# @package _global_
# Train the evaluators of text style transfer once: the TextCNN judge and the LSTM language model.
# Publish runs/style_evaluators/<date>/judge -> checkpoints/style_evaluators/judge and .../lm -> checkpoints/style_evaluators/lm.
defaults:
  - override /agent: style_evaluators
  - override /dataset: yelp

experiment: style_evaluators
task: style_transfer
num_threads: 1
agent:
  judge:
    steps: 3000
  lm:
    steps: 800
    lr: 0.003
eval:
  paper: {judge_accuracy: 97.47}  # Wu et al. Section IV-B: the paper's TextCNN judge, accuracy (%) on its test data
