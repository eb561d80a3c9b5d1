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
  # Tsai et al. Section VIII-A (20.74 N measured for a 19.61 N target, 5.8 %) and Fig. 6 (IK error)
  paper: {ik_mean_error_mm: 1.4e-12, force_target_N: 19.61, force_measured_N: 20.74, force_error_pct: 5.8}
  targets:
    - {name: steady_state_within_0.5pct, metric: force_abs_error_pct, op: "<=", value: 0.5}
    - {name: max_below_1.5x, metric: overshoot_ratio, op: "<=", value: 1.5}
