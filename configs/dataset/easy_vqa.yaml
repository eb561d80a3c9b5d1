# @package data
# easy-VQA 1.0 (PyPI easy-vqa, MIT): 4,000 train / 1,000 test 64x64 images, one shape each (irobotics/datasets/easy_vqa.py).
# Fields: irobotics/datasets/config.py (EasyVQAConfig)
defaults:
  - easy_vqa_schema
  - _self_
