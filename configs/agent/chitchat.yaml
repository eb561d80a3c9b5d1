# Seq2seq chit-chat: LSTM encoder-decoder with attention (Wu et al. 2019, III-C, ref. [43]).
# Every field: irobotics/agents/chitchat/config.py
defaults:
  - chitchat_schema
  - _self_
