# The paper's cross-aligned model with style auto-encoder (Wu et al. 2019, III-C). Fields: irobotics/agents/style_transfer/config.py
defaults:
  - cross_aligned_schema
  - _self_
