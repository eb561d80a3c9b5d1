# @package _global_
# A short run of ogm_house for a first look: 320x240 frames, the first 600 frames of the tour (about three
# rooms, no return to the start). Its figures are not the targets' figures (those are ogm_house's).
defaults:
  - override /env: house
  - override /agent: null

experiment: ogm_house_quick
task: ogm
num_threads: 1
env:
  image_width: 320
  image_height: 240
  slam:
    ba_worker: false  # the local BA inline (a worker process gives the same results, slower: benchmarks/ogm_speed.py)
  max_frames: 600
eval:
  checkpoint_kind: null
  episodes: 1
  seed_base: 1000000
