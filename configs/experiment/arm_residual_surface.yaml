# @package _global_
# RA605 circle on a compliant surface (Section VII-B) under contact the controller does not know (irobotics/envs/arm/mismatch.py): the
# paper's PI kinematic impedance controller, analytic_best (tare + stiffness RLS + PID force loop on the set-point,
# gains from benchmarks/arm_analytic_grid.py on dev seeds) and an SB3 SAC residual on x_d on top of analytic_best.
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
  action_scale: 0.0005  # 0.5 mm per axis: at 20 kN/m that is 10 N, at 1 kN/m 0.5 N
  # analytic_best: the best of 12 candidates on dev seeds 500,000-500,005 (benchmarks/arm_analytic_grid.py --scenario
  # surface --dev 6; results/arm_analytic_grid_surface.json): force RMSE 0.636 N + position RMSE 1.888 mm on the dev set
  fl_kp: 0.3
  fl_ki: 1.0
  fl_kd: 0.0
  fl_adapt: false
  fl_tangential: 0.3
  # the surface's tilt fed forward from an online plane fit (irobotics/control/arm/force_loop.py:PlaneRLS); forgetting
  # time from {10, 30} s on dev seeds 500,000-500,015 (benchmarks/arm_plane_feedforward.py)
  fl_plane: true
  fl_plane_forget: 10.0
  fl_plane_window: 20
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
