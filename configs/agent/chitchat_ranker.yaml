# Response ranker: dual encoder over frozen all-MiniLM-L6-v2 embeddings, in-batch InfoNCE.
# Every field: irobotics/agents/chitchat/ranker.py (RankerConfig)
defaults:
  - chitchat_ranker_schema
  - _self_
