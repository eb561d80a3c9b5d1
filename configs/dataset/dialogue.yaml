# @package data
# chatterbot-corpus English pairs, vendored under data/dialogue/ (checksummed), split by the hash of the prompt.
# Fields: irobotics/datasets/dialogue.py (DialogueDataConfig)
defaults:
  - dialogue_schema
  - _self_
