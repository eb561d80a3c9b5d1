# @package _global_
# RA605 force regulation on a load cell (Section VIII-A): PI kinematic impedance control with the
# analytic IK in the loop, target 19.61 N. Analytic controller: eval needs no checkpoint.
defaults:
  - override /env: arm_force
  - override /agent: null

experiment: arm_force_regulation
task: arm
eval:
  episodes: 1
