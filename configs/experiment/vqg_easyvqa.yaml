# @package _global_
# The paper's VQG (Wu et al. 2019, III-D: E_I, Gumbel-softmax CVAE E_z / G, D1, D2) trained and judged on easy-VQA
# (irobotics/tasks/vqg_easyvqa.py): E_I pretrained on each train image's shape and colour, answerability judged by an
# independent VQA answerer (checkpoints/vqa_answerer_easyvqa) against easy-VQA's grammar.
defaults:
  - override /agent: vqg
  - override /dataset: easy_vqa

experiment: vqg_easyvqa
task: vqg_easyvqa
num_threads: 2
agent:
  verify: false  # the perception check reads the generated scenes' attributes
  ez_canonical: false  # easy-VQA has no frames: E_z reads the raw question
  steps: 2500
  pretrain_epochs: 20  # 5 epochs (the scenes' setting) left the shape at chance on the val images (0.375; colour 1.000)
  n_samples: 100
eval:
  seed_base: 1000000
  checkpoint_kind: vqg
  targets:
    - {name: answerable_ge_0.90, metric: answerable, op: ">=", value: 0.90}
    - {name: distinct_per_image_ge_8, metric: distinct_per_image, op: ">=", value: 8.0}
  baseline_checkpoints:
    vqg_easyvqa_no_d2: checkpoints/vqg_easyvqa_no_d2
    vqg_easyvqa_no_latent: checkpoints/vqg_easyvqa_no_latent
