# VQG: Gumbel-softmax CVAE (E_z, G) with D1 (professor forcing) and D2 (relatedness), Wu et al. 2019.
# Every field: irobotics/agents/vqg/config.py
defaults:
  - vqg_schema
  - _self_
