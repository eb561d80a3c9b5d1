# @package _global_
# Ablation of vqg: no latent (a plain LSTM captioner from the image feature, maximum likelihood only,
# questions drawn by token sampling); same E_I (agent.encoder_init).
defaults:
  - override /agent: vqg
  - override /dataset: vqg_scenes

experiment: vqg_no_latent
task: vqg
num_threads: 1
agent:
  latent: false
  use_d1: false
  use_d2: false
  decode: sample
eval:
  seed_base: 1000000
  checkpoint_kind: vqg
  paper: {dm: 0.879, ri: 0.917, rs: 0.996, distinct_per_image: 15.7}  # Wu et al. Section IV-C (human-judged, 50 images)
  targets:
    - {name: dm_ge_0.9, metric: dm, op: ">=", value: 0.90}
    - {name: ri_ge_0.95, metric: ri, op: ">=", value: 0.95}
    - {name: rs_ge_0.99, metric: rs, op: ">=", value: 0.99}
    - {name: distinct_per_image_ge_16, metric: distinct_per_image, op: ">=", value: 16.0}
    - {name: gen_le_0.5s, metric: measured.gen_seconds_per_image_median, op: "<=", value: 0.5}
