# @package _global_
# RA605 force-compliance teaching (Section VI, Fig. 5): torque mode, gravity + friction compensation,
# inward dynamics from the F/T sensor; the demonstration is recorded into a LeRobotDataset under the
# run directory and replayed by the joint position controller. Analytic controller.
defaults:
  - override /env: arm_teaching
  - override /agent: null

experiment: arm_compliant_teaching
task: arm
eval:
  episodes: 1
