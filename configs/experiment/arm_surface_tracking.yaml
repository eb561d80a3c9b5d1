# @package _global_
# RA605 circular trajectory on a compliant surface (Section VII-B, Fig. 7). Analytic controller.
defaults:
  - override /env: arm_surface
  - override /agent: null

experiment: arm_surface_tracking
task: arm
eval:
  episodes: 1
