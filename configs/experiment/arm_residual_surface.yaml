# @package _global_
# RA605 circle on a compliant surface (Section VII-B) under contact the controller does not know (irobotics/envs/arm/mismatch.py): the
# paper's PI kinematic impedance controller, analytic_best (tare + stiffness RLS for the goal depth + PID force loop on
# the set-point + the surface's tilt fed forward, gains from studies/arm_analytic_grid.py on dev seeds) and an SB3 SAC residual on
# the impedance force reference on top of analytic_best.
defaults:
  - override /env: arm_surface
  - override /agent: sac_residual_arm

experiment: arm_residual_surface
task: arm
num_threads: 1
env:
  base: analytic_best
  observe_controller: true
  reward_mode: tracking
  reward_effort: 0.01
  reward_press_weight: 0.05  # the press's force errors would drown the circle's
  # the reward relative to a shadow analytic_best arm on the same condition (doing nothing scores 0): on dev seeds
  # 500,000-500,023 it was +10.4 % worse than analytic_best, the absolute reward +19.7 % (docs/arm.md)
  reward_relative: true
  action_scale: 0.0005  # unused with residual_on=force_ref (the x_d residual: 0.5 mm per axis); part of the interface
  # the residual adds up to 1 N along the normal to the force the impedance filter sees, low-passed over 0.2 s, no
  # in-plane authority (with 3 N it over-pressed soft contacts on dev seeds 500,000-500,023)
  residual_on: force_ref
  residual_force_N: 1.0
  residual_force_xy_N: 0.0
  residual_tau: 0.2
  # the deployment guards of arm_residual_force, unchanged: stiffness gate (full authority up to 2 kN/m, none from
  # 3 kN/m on, opening over 0.25 s, held from the end of the press, read on 10-tick means) and sign shield
  residual_gate_K: [2000.0, 3000.0]
  residual_gate_open_s: 0.25
  residual_gate_hold: true
  residual_gate_window: 10
  residual_shield_N: [0.1, 0.3]
  # analytic_best: the in-plane factor from 12 candidates on dev seeds 500,000-500,005 (studies/arm_analytic_grid.py
  # --scenario surface --dev 6); k_p, k_i the best of 25 with the plane fit, the held goal depth and the integrator
  # from the press end on dev seeds 500,000-500,015 (--dev 16 --plane --goal-hold --after-press;
  # results/arm_analytic_grid_surface_plane_goal_after_press.json): force RMSE 0.146 N + position RMSE 1.911 mm
  fl_kp: 0.4
  fl_ki: 20.0
  fl_kd: 0.0
  fl_adapt: false
  fl_tangential: 0.3
  # the surface's tilt fed forward from an online plane fit (irobotics/control/arm/force_loop.py:PlaneRLS); forgetting
  # time from {10, 30} s on dev seeds 500,000-500,015 (studies/arm_plane_feedforward.py)
  fl_plane: true
  fl_plane_forget: 10.0
  fl_plane_window: 20
  # the press's goal depth from the RLS estimates of K_e and x_e, held from the end of the press (over the circle
  # they drift); the gain stays nominal. Without it the soft contacts keep an offset of -0.45 to -0.76 N
  # (studies/arm_error_budget.py --scenario surface)
  fl_goal_hold: true
  # the force loop integrates from the end of the press on (conditional integration): integrated through the press,
  # its transient winds the integrator up and the slow unwinding leaves an offset over the circle
  fl_integrate_press: false
agent:
  gamma: 0.99
  gradient_steps: 8
  target_entropy: -6.0
  time_limit_min: 22.0
  num_envs: 32
eval:
  checkpoint_kind: arm_residual
  episodes: 16
  seed_base: 1000000
  targets:
    - {name: rmse_50pct_below_paper, metric: force_rmse_reduction_vs_paper.residual, op: ">=", value: 0.5}
    - {name: rmse_20pct_below_analytic_best, metric: force_rmse_reduction_vs_analytic_best.residual, op: ">=", value: 0.2}
    - {name: no_condition_5pct_worse, metric: worst_condition_ratio.residual, op: "<=", value: 1.05}
    - {name: peak_no_higher, metric: peak_force_N.residual, op: "<=", ref: peak_force_N.analytic_best}
    - {name: position_no_worse, metric: position_rmse_mm.residual, op: "<=", ref: position_rmse_mm.analytic_best}
