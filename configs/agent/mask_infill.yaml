# Mask-and-infill style transfer (the stronger model). Fields: irobotics/agents/style_transfer/config.py
defaults:
  - mask_infill_schema
  - _self_
