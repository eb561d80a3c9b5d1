# TextCNN judge + LSTM language model (the evaluators). Fields: irobotics/agents/style_transfer/config.py
defaults:
  - style_evaluators_schema
  - _self_
