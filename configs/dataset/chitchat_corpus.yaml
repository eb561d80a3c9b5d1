# @package data
# The Chit-Chat Challenge conversations (chitchat-dataset 0.9.0, MIT; checked by SHA-256), split by conversation.
# Fields: irobotics/datasets/chitchat_corpus.py (ChitChatCorpusConfig)
defaults:
  - chitchat_corpus_schema
  - _self_
