# FSS-CNN classifier (Hwang and Hwang 2019). Every field: irobotics/agents/fss_cnn/config.py
defaults:
  - fss_cnn_schema
  - _self_
