# @package data
# Generated scenes with scene graphs and 3-5 questions each (irobotics/datasets/scenes.py).
# data.test_seed=K scores a fresh test split; data.real_images=DIR data.real_annotations=CSV|JSON adds
# real VQG-format data (BLEU, distinct). Fields: irobotics/datasets/config.py (VQGScenesConfig)
defaults:
  - vqg_scenes_schema
  - _self_
